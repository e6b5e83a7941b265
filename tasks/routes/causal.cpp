// Maximum causal entropy over routes (Ziebart, Bagnell & Dey 2010, "Modeling Interaction via the
// Principle of Maximum Causal Entropy", ICML, §5: the soft Bellman recursion
//   Q_t(s, a) = r(s, a) + E[V_{t+1}(s')],   V_t(s) = log Σ_a exp Q_t(s, a),   π_t = exp(Q_t − V_t))
// solved by the engine's own finite-horizon solver (engine::SolveFiniteHorizon, Backup::kSoftCausal)
// on the road graph written out as a tabular MDP, and its expected feature counts from the
// engine's forward recursion (FiniteHorizonStateVisitation). It shares no code with
// path_model.cpp's passes, so on this deterministic MDP, where the causal and the 2008 recursions
// coincide (ALGORITHMS.md §5), agreement between the two is an independent check of both.
//
// The MDP toward destination g: a state per road, plus a sink; action k of road a is its k-th
// transition (rewards θ·F_t), the actions past a road's out-degree lead to the sink. g and the
// sink are terminal, g worth +B and the sink −B (B = 500): the solver's values after the horizon
// are 0, not the −∞ of "g not reached", so the bonus makes the routes that reach g outweigh
// every other by e^{B − |θ·f| spread}, far below round-off; log Z(o → g) = V_0(o) − B.

#include <algorithm>

#include "engine/assert.h"
#include "engine/solvers.h"
#include "engine/visitation.h"
#include "tasks/routes/learning.h"

namespace apprentice::tasks::routes {

namespace {
constexpr double kBonus = 500.0;
}

CausalPass CausalRoutePass(const PathModel& m, const Eigen::VectorXd& theta, int destination, int horizon,
                           const std::vector<std::pair<int, double>>& origins) {
  const EdgeGraph& e = m.edges();
  const int roads = m.NumRoads(), sink = roads, S = roads + 1;
  int A = 1;
  for (int a = 0; a < roads; ++a) A = std::max(A, e.offsets[static_cast<size_t>(a) + 1] - e.offsets[static_cast<size_t>(a)]);
  engine::TabularMdp mdp;
  engine::TransitionsBuilder tb(S, A);
  std::vector<Eigen::Triplet<double, int32_t>> sa;
  for (int a = 0; a < S; ++a) {
    const int begin = a < roads ? e.offsets[static_cast<size_t>(a)] : 0, n = a < roads ? e.offsets[static_cast<size_t>(a) + 1] - begin : 0;
    for (int k = 0; k < A; ++k) {
      tb.Add(a, k, k < n ? e.target[static_cast<size_t>(begin + k)] : sink, 1.0);
      if (k < n)
        for (int f = 0; f < kNumFeatures; ++f)
          if (const double v = m.TransitionFeatures(begin + k)[f]; v != 0.0) sa.emplace_back(a * A + k, f, v);
    }
  }
  Result<engine::Transitions> t = std::move(tb).Build();
  APPRENTICE_ASSERT(t.ok());
  mdp.transitions = std::move(*t);
  mdp.state_features = engine::FeatureMatrix(S, kNumFeatures);
  mdp.state_action_features = engine::FeatureMatrix(int64_t{S} * A, kNumFeatures);
  mdp.state_action_features.setFromTriplets(sa.begin(), sa.end());
  mdp.initial = Eigen::VectorXd::Zero(S);
  mdp.initial[0] = 1.0;
  mdp.gamma = 1.0, mdp.horizon = horizon;
  mdp.terminal.assign(static_cast<size_t>(S), 0);
  mdp.terminal[static_cast<size_t>(destination)] = mdp.terminal[static_cast<size_t>(sink)] = 1;

  engine::Reward reward;
  reward.state = Eigen::VectorXd::Zero(S);
  reward.state[destination] = kBonus, reward.state[sink] = -kBonus;
  reward.state_action = mdp.state_action_features * theta;
  const engine::FiniteHorizonResult solved = engine::SolveFiniteHorizon(mdp, reward, horizon, engine::Backup::kSoftCausal, 1.0);

  CausalPass out;
  Eigen::VectorXd start = Eigen::VectorXd::Zero(S);
  for (const auto& [o, count] : origins) {
    out.log_z.push_back(solved.values[0][o] - kBonus);
    start[o] += count;
  }
  // E[f] = Σ_t Σ_{s non-terminal} D_t(s) Σ_a π_t(a|s) F(s, a)
  std::vector<Eigen::VectorXd> per_step;
  (void)engine::FiniteHorizonStateVisitation(mdp, solved.policy, start, 1.0, &per_step);
  out.expected = Eigen::VectorXd::Zero(kNumFeatures);
  for (size_t step = 0; step < per_step.size(); ++step) {
    const engine::PolicyTable& pi = solved.policy.steps[step].Probabilities();
    Eigen::VectorXd sa_visits = Eigen::VectorXd::Zero(int64_t{S} * A);
    for (int s = 0; s < roads; ++s) {
      if (s == destination || per_step[step][s] == 0.0) continue;
      for (int k = 0; k < A; ++k) sa_visits[int64_t{s} * A + k] = per_step[step][s] * pi(s, k);
    }
    out.expected += mdp.state_action_features.transpose() * sa_visits;
  }
  return out;
}

}  // namespace apprentice::tasks::routes
