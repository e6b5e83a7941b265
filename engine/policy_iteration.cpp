// Howard's policy iteration to a certified fixed point, for experts whose demonstrations must
// reproduce to round-off (issue: value iteration's greedy ties, broken within twice its error
// bound, moved μ_E by 1e-4 to 1e-3 between runs and solver settings).
//
// Warm start: value iteration's greedy policy at a 1e-8 residual (a looser one, 1e-6 or 1e-4, cost
// more improvements than it saved sweeps on the 256² Abbeel & Ng world). Then repeat: evaluate π
// to round-off (EvaluatePolicy, from the previous values), improve only where some action beats
// π(s) by more than the band, until nothing changes (a policy whose exact values no action improves on by more than the band
// is optimal to within band/(1−γ)). Finally the canonical tie break: in every state the lowest
// action id whose Q lies within the band of the best, against the exact values.

#include <algorithm>
#include <cmath>

#include "engine/solvers.h"

namespace apprentice::engine {

namespace {

// Q(s, a) = R(s, a) + γ Σ_j P(s_j | s, a) V(s_j); terminal states hold r(s) in every column
PolicyTable QValues(const TabularMdp& mdp, const Reward& reward, const Eigen::VectorXd& v) {
  const int S = mdp.num_states(), A = mdp.num_actions();
  PolicyTable q(S, A);
  for (StateId s = 0; s < S; ++s) {
    const auto succ = mdp.transitions.Successors(s);
    for (ActionId a = 0; a < A; ++a) {
      if (mdp.IsTerminal(s)) {
        q(s, a) = reward.At(s, a, A);
        continue;
      }
      double expected = 0.0;
      for (size_t j = 0; j < succ.size(); ++j)
        expected += mdp.transitions.Probability(s, a, static_cast<int>(j)) * v[succ[j]];
      q(s, a) = reward.At(s, a, A) + mdp.gamma * expected;
    }
  }
  return q;
}

}  // namespace

Result<PolicyIterationResult> SolvePolicyIteration(const TabularMdp& mdp, const Reward& reward,
                                                   const PolicyIterationOptions& options) {
  if (!(mdp.gamma < 1.0)) return Error{"policy iteration needs a discount below 1"};
  ValueIterationOptions vo;
  vo.tolerance = 1e-8;
  vo.stop = options.stop;
  const ValueIterationResult warm = SolveValueIteration(mdp, reward, vo);
  if (warm.cancelled) return Error{"cancelled"};
  std::vector<ActionId> actions = warm.greedy.Actions();
  const int S = mdp.num_states(), A = mdp.num_actions();
  PolicyIterationResult out;
  for (out.improvements = 0;; ++out.improvements) {
    if (options.stop.stop_requested()) return Error{"cancelled"};
    if (out.improvements > options.max_improvements)
      return Error{"policy iteration did not settle in " + std::to_string(options.max_improvements) + " improvements"};
    const Policy pi = Policy::Deterministic(actions, A);
    // warm: value iteration's values first, then the previous policy's (each differs little)
    Result<Eigen::VectorXd> v = EvaluatePolicy(mdp, reward, pi, out.improvements == 0 ? warm.values : out.values);
    if (!v) return v.error();
    const double scale = std::max(1.0, v->cwiseAbs().maxCoeff());
    out.band = options.relative_band * scale;
    out.values = *v;
    out.q = QValues(mdp, reward, *v);
    bool changed = false;
    for (StateId s = 0; s < S; ++s) {
      Eigen::Index best = 0;
      const double q_best = out.q.row(s).maxCoeff(&best);
      if (q_best > out.q(s, actions[s]) + out.band) actions[s] = static_cast<ActionId>(best), changed = true;
    }
    if (!changed) break;
  }
  // the canonical tie break against the exact values
  for (StateId s = 0; s < S; ++s) {
    const double q_best = out.q.row(s).maxCoeff();
    for (ActionId a = 0; a < A; ++a)
      if (out.q(s, a) >= q_best - out.band) {
        actions[s] = a;
        break;
      }
  }
  out.greedy = Policy::Deterministic(actions, A);
  out.residual = BellmanResidual(mdp, reward, out.values);
  return out;
}

}  // namespace apprentice::engine
