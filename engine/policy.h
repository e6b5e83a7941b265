#pragma once
// Policies over a tabular MDP: deterministic, stochastic, time-varying (finite horizon) and
// mixtures (Abbeel & Ng 2004 §3: draw one component at t = 0, then follow it all episode).

#include <Eigen/Core>
#include <vector>

#include "engine/mdp.h"
#include "engine/rng.h"

namespace apprentice::engine {

/// Row-major S × A table of π(a|s).
using PolicyTable = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// π(a|s) as an S × A row-stochastic table. Deterministic policies also keep their actions.
/// Thread contract: a value; const use is thread safe.
class Policy {
 public:
  Policy() = default;
  /// π(a|s) = 1 for a = actions[s].
  static Policy Deterministic(std::vector<ActionId> actions, int num_actions);
  /// Rows must be non-negative and sum to 1 (checked by APPRENTICE_ASSERT).
  static Policy Stochastic(PolicyTable probabilities);
  /// π(a|s) = 1/A.
  static Policy Uniform(int num_states, int num_actions);

  int num_states() const { return static_cast<int>(probabilities_.rows()); }
  int num_actions() const { return static_cast<int>(probabilities_.cols()); }
  bool IsDeterministic() const { return !actions_.empty(); }
  /// The action of a deterministic policy.
  ActionId Action(StateId s) const { return actions_[s]; }
  const std::vector<ActionId>& Actions() const { return actions_; }
  double Probability(StateId s, ActionId a) const { return probabilities_(s, a); }
  const PolicyTable& Probabilities() const { return probabilities_; }
  /// The most likely action (lowest id on ties).
  ActionId MostLikely(StateId s) const;
  ActionId Sample(StateId s, Rng& rng) const;

 private:
  PolicyTable probabilities_;  // S × A
  std::vector<ActionId> actions_;  // deterministic policies only
};

/// Finite-horizon policy: steps[t] acts at time t (t = 0..H-1).
struct TimeVaryingPolicy {
  std::vector<Policy> steps;
};

/// Σ λ_i π_i with λ on the simplex; a rollout draws i ~ λ once at t = 0 and follows π_i, so its
/// feature expectations are Σ λ_i μ(π_i) (redrawing at every step would not be).
struct MixturePolicy {
  std::vector<Policy> components;
  Eigen::VectorXd weights;  // λ, non-negative, sums to 1
  int Draw(Rng& rng) const;
};

}  // namespace apprentice::engine
