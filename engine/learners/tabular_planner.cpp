#include "engine/learners/tabular_planner.h"

#include <chrono>
#include <cmath>

#include "engine/rng.h"
#include "engine/solvers.h"
#include "engine/visitation.h"

namespace apprentice::learners {

TabularPlanner::TabularPlanner(const engine::TabularMdp& mdp, TabularPlannerOptions options)
    : mdp_(mdp), options_(options) {}

Result<BestResponse> TabularPlanner::Solve(const Eigen::VectorXd& w, std::stop_token stop) {
  return SolveWith(w, nullptr, std::move(stop));
}

Result<BestResponse> TabularPlanner::SolveLossAugmented(const Eigen::VectorXd& w,
                                                        const Eigen::VectorXd& state_loss,
                                                        std::stop_token stop) {
  if (state_loss.size() != mdp_.num_states())
    return Error{"the loss has " + std::to_string(state_loss.size()) + " entries, the MDP " +
                 std::to_string(mdp_.num_states()) + " states"};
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
  if (state_loss) reward.state += *state_loss;
  Eigen::VectorXd& warm = state_loss ? warm_loss_ : warm_;

  engine::ValueIterationOptions vi_options;
  vi_options.tolerance = options_.tolerance;
  vi_options.stop = stop;
  if (options_.warm_start && warm.size() == mdp_.num_states()) vi_options.initial_values = warm;
  engine::ValueIterationResult vi = engine::SolveValueIteration(mdp_, reward, vi_options);
  if (vi.cancelled) return Error{"cancelled"};
  if (!vi.converged) return Error{"value iteration did not converge (sweep budget or NaN reward)"};
  warm = vi.values;

  Result<Eigen::VectorXd> d = engine::DiscountedStateVisitation(mdp_, vi.greedy);
  if (!d) return d.error();
  const double s = options_.scale ? 1.0 - mdp_.gamma : 1.0;
  BestResponse out;
  out.mu = engine::FeatureExpectationsFromVisitation(mdp_, *d, vi.greedy) * s;
  out.value = mdp_.initial.dot(vi.values) * s / factor;
  if (state_loss) out.loss = state_loss->dot(*d) * s;
  out.policy = std::make_shared<const engine::Policy>(std::move(vi.greedy));
  out.stats.sweeps = vi.sweeps;
  out.stats.residual = vi.residual;
  out.stats.converged = vi.converged;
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
