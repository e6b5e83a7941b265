#include "engine/learners/tabular_planner.h"

#include <chrono>
#include <cmath>

#include "engine/linear_solve.h"
#include "engine/learners/mmp.h"
#include "engine/bellman_backup.h"
#include "engine/numeric.h"

#include "engine/rng.h"
#include "engine/solvers.h"
#include "engine/visitation.h"

namespace apprentice::learners {
namespace {

struct PolicyIterationResult {
  std::vector<engine::ActionId> policy;
  Eigen::VectorXd values;
  int evaluations = 0;
  double residual = 0.0;  // Bellman optimality residual of the final values
};

// Howard's policy iteration; `tie` is the improvement threshold and the tie tolerance of the
// final greedy pick (lowest action id within `tie` of the best, as in SolveValueIteration).
Result<PolicyIterationResult> PolicyIteration(const engine::TabularMdp& mdp, const engine::Reward& r,
                                              std::vector<engine::ActionId> pi, Eigen::VectorXd v,
                                              double tie_rel, const std::stop_token& stop) {
  const int S = mdp.num_states();
  const int A = mdp.num_actions();
  if (static_cast<int>(pi.size()) != S) pi.assign(S, 0);
  Eigen::VectorXd rpi(S);
  std::vector<double> q(A);
  PolicyIterationResult out;
  // evaluation accuracy follows the policy's motion: relative residual 1e-3 after a round that
  // switched more than 1 % of the states (w moved far: values only need to point the way), 1e-7
  // otherwise (small changes: loose values would cause spurious switches), and 1e-13 to confirm a
  // stable policy; the improvement test runs on those exact values before PI may stop
  bool exact = false;
  bool many_changes = false;
  for (int iter = 0; iter < 500; ++iter) {
    if (stop.stop_requested()) return Error{"cancelled"};
    for (engine::StateId s = 0; s < S; ++s) rpi[s] = mdp.IsTerminal(s) ? r.state[s] : r.At(s, pi[s], A);
    Result<Eigen::VectorXd> sol =
        engine::SolveSparse(engine::PolicySystem(mdp, engine::Policy::Deterministic(pi, A)), rpi, v,
                    exact ? 1e-13 : (many_changes ? 1e-3 : 1e-7));
    if (!sol) return sol.error();
    v = std::move(*sol);
    ++out.evaluations;
    const double tie = tie_rel * (1.0 + v.cwiseAbs().maxCoeff());
    bool changed = false;
    int switches = 0;
    double residual = 0.0;
    for (engine::StateId s = 0; s < S; ++s) {
      if (mdp.IsTerminal(s)) continue;
      engine::BackupStateQ(mdp, r, v, s, q.data());
      const double best = *std::max_element(q.begin(), q.end());
      residual = std::max(residual, best - v[s]);
      if (q[pi[s]] < best - tie) {
        pi[s] = engine::TieBrokenArgmax(Eigen::Map<const Eigen::VectorXd>(q.data(), A), tie);
        changed = true;
        ++switches;
      }
    }
    out.residual = residual;
    if (!changed && !exact) {
      exact = true;  // confirm on exact values
      continue;
    }
    if (changed) exact = false;
    many_changes = switches * 100 > S;
    if (!changed) {
      // the convention of every planner: the lowest action id within `tie` of the best
      for (engine::StateId s = 0; s < S; ++s) {
        if (mdp.IsTerminal(s)) continue;
        engine::BackupStateQ(mdp, r, v, s, q.data());
        pi[s] = engine::TieBrokenArgmax(Eigen::Map<const Eigen::VectorXd>(q.data(), A), tie);
      }
      out.policy = std::move(pi);
      out.values = std::move(v);
      return out;
    }
  }
  return Error{"policy iteration did not settle within 500 improvements"};
}

}  // namespace

TabularPlanner::TabularPlanner(const engine::TabularMdp& mdp, TabularPlannerOptions options)
    : mdp_(mdp), options_(options) {}

Result<BestResponse> TabularPlanner::Solve(const Eigen::VectorXd& w, std::stop_token stop) {
  return SolveWith(w, nullptr, std::move(stop));
}

Result<LossAugmentation> TabularPlanner::MmpLoss(const std::vector<engine::Trajectory>* demonstrations,
                                                 double loss_weight) const {
  if (!demonstrations || demonstrations->empty())
    return Error{"Maximum Margin Planning needs the demonstrations' states for its loss"};
  if (!(loss_weight >= 0.0) || !std::isfinite(loss_weight)) return Error{"the loss weight must be finite and >= 0"};
  LossAugmentation out;
  out.loss = DisagreementLoss(mdp_.num_states(), mdp_.num_actions(), *demonstrations, loss_weight);
  return out;
}

Result<BestResponse> TabularPlanner::SolveLossAugmented(const Eigen::VectorXd& w,
                                                        const Eigen::VectorXd& state_loss,
                                                        std::stop_token stop) {
  const int64_t S = mdp_.num_states();
  if (state_loss.size() != S && state_loss.size() != S * mdp_.num_actions())
    return Error{"the loss has " + std::to_string(state_loss.size()) + " entries, the MDP " + std::to_string(S) +
                 " states (a per-state loss) or " + std::to_string(S * mdp_.num_actions()) + " state-actions"};
  return SolveWith(w, &state_loss, std::move(stop));
}

Result<BestResponse> TabularPlanner::SolveWith(const Eigen::VectorXd& w,
                                               const Eigen::VectorXd* state_loss,
                                               std::stop_token stop) {
  const auto t0 = std::chrono::steady_clock::now();
  if (w.size() != mdp_.num_features())
    return Error{"the weights have " + std::to_string(w.size()) + " entries, the task " +
                 std::to_string(mdp_.num_features()) + " features"};
  if (!w.allFinite()) return Error{"the weights are not finite (NaN or infinity)"};
  const double norm = w.norm();
  // with a loss the scale of w matters (it trades off against l), so never normalise then
  const double factor = (options_.normalize && !state_loss && norm > 0.0) ? 1.0 / norm : 1.0;
  engine::Reward reward = engine::LinearReward(mdp_, w * factor);
  const bool per_action = state_loss && state_loss->size() != mdp_.num_states();
  if (state_loss && !per_action) reward.state += *state_loss;
  if (per_action) {
    if (reward.state_action.size() == 0) reward.state_action = Eigen::VectorXd::Zero(state_loss->size());
    reward.state_action += *state_loss;
  }
  Eigen::VectorXd& warm = state_loss ? warm_loss_ : warm_;

  std::vector<engine::ActionId>& warm_policy = state_loss ? warm_policy_loss_ : warm_policy_;
  engine::Policy greedy;
  Eigen::VectorXd values;
  BestResponse out;
  if (options_.method == PlannerMethod::kPolicyIteration) {
    Result<PolicyIterationResult> pi =
        options_.warm_start ? PolicyIteration(mdp_, reward, warm_policy, warm, 1e-10, stop)
                            : PolicyIteration(mdp_, reward, {}, Eigen::VectorXd(), 1e-10, stop);
    if (!pi) return pi.error();
    out.stats.sweeps = pi->evaluations;
    out.stats.residual = pi->residual;
    warm_policy = pi->policy;
    values = std::move(pi->values);
    greedy = engine::Policy::Deterministic(std::move(pi->policy), mdp_.num_actions());
  } else {
    engine::ValueIterationOptions vi_options;
    vi_options.tolerance = options_.tolerance;
    vi_options.stop = stop;
    if (options_.warm_start && warm.size() == mdp_.num_states()) vi_options.initial_values = warm;
    engine::ValueIterationResult vi = engine::SolveValueIteration(mdp_, reward, vi_options);
    if (vi.cancelled) return Error{"cancelled"};
    if (!vi.converged) return Error{"value iteration did not converge (sweep budget or NaN reward)"};
    out.stats.sweeps = vi.sweeps;
    out.stats.residual = vi.residual;
    values = std::move(vi.values);
    greedy = std::move(vi.greedy);
  }
  if (options_.warm_start) warm = values;

  // occupancy: (I − γP_πᵀ) d = D
  Result<Eigen::VectorXd> d =
      engine::SolveSparse(engine::PolicySystem(mdp_, greedy), mdp_.initial, options_.warm_start ? warm_d_ : Eigen::VectorXd(), 1e-13, true);
  if (!d) return d.error();
  warm_d_ = *d;
  const double s = options_.scale ? 1.0 - mdp_.gamma : 1.0;
  out.mu = engine::FeatureExpectationsFromVisitation(mdp_, *d, greedy) * s;
  out.value = mdp_.initial.dot(values) * s / factor;
  if (state_loss && !per_action) out.loss = state_loss->dot(*d) * s;
  if (per_action) {
    const int A = mdp_.num_actions();
    double loss = 0.0;
    for (engine::StateId st = 0; st < mdp_.num_states(); ++st)
      if (!mdp_.IsTerminal(st))  // a terminal state's reward is r(s) alone
        for (int a = 0; a < A; ++a) loss += (*d)[st] * greedy.Probability(st, a) * (*state_loss)[int64_t{st} * A + a];
    out.loss = loss * s;
  }
  out.policy = std::make_shared<const engine::Policy>(std::move(greedy));
  out.stats.converged = true;
  out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

Result<Eigen::VectorXd> TabularPlanner::Evaluate(const engine::Policy& policy) {
  Result<Eigen::VectorXd> mu = engine::FeatureExpectations(mdp_, policy);
  if (!mu) return mu.error();
  if (options_.scale) *mu *= 1.0 - mdp_.gamma;
  return mu;
}

engine::Policy TabularPlanner::RandomBehaviour(uint64_t seed) const {
  engine::Rng rng(seed);
  std::vector<engine::ActionId> actions(mdp_.num_states());
  for (auto& a : actions) a = static_cast<engine::ActionId>(rng.UniformInt(mdp_.num_actions()));
  return engine::Policy::Deterministic(std::move(actions), mdp_.num_actions());
}

}  // namespace apprentice::learners
