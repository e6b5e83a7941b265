#pragma once
// Demonstrations and rollouts as state/action sequences, and their empirical feature
// expectations (Abbeel & Ng 2004, eq. 5): μ̂ = 1/m Σ_i Σ_t γ^t φ(s_t^(i)).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/mdp.h"
#include "engine/policy.h"
#include "engine/rng.h"

namespace apprentice::engine {

/// states[t] for t = 0..L−1; actions[t] is the action taken in states[t] (actions may be empty
/// when only states were recorded, or one shorter than states when the last state is final).
struct Trajectory {
  std::vector<StateId> states;
  std::vector<ActionId> actions;
};

/// A rollout of `policy` for at most `length` states, starting at `start` (−1: drawn from the
/// MDP's start distribution); it stops after entering a terminal state.
Trajectory SampleTrajectory(const TabularMdp& mdp, const Policy& policy, int length, Rng& rng,
                            StateId start = -1);
/// Draws a component i ~ λ once, then follows π_i (Abbeel & Ng's mixed policy).
Trajectory SampleTrajectory(const TabularMdp& mdp, const MixturePolicy& policy, int length,
                            Rng& rng, StateId start = -1);
/// `count` rollouts from one seed (rollout i uses the i-th split of the seed's stream).
std::vector<Trajectory> SampleTrajectories(const TabularMdp& mdp, const Policy& policy, int count,
                                           int length, uint64_t seed);

/// The number of steps H after which the discounted tail Σ_{t≥H} γ^t ≤ tail (per unit feature):
/// H = ⌈log_γ(tail·(1−γ))⌉; 917 for γ = 0.99, tail = 0.01.
int HorizonForTail(double gamma, double tail);

/// Empirical feature expectations with the bookkeeping ALGORITHMS.md §1 asks for.
struct FeatureExpectationEstimate {
  Eigen::VectorXd mu;      ///< unscaled unless `scaled`
  bool scaled = false;     ///< multiplied by (1−γ)
  int count = 0;           ///< m
  int min_length = 0;
  int max_length = 0;
  int tail_horizon = 0;    ///< H for a dropped tail ≤ 0.01 per component (unscaled)
  int truncated = 0;       ///< trajectories shorter than H that do not end in a terminal state
  double max_missing_tail = 0.0;  ///< largest γ^L/(1−γ) over the truncated ones (unscaled)
};

struct EmpiricalOptions {
  double gamma = 0.99;
  bool scale = false;  ///< multiply by (1−γ) (Abbeel & Ng's convention, μ ∈ [0, 1]^k)
};

/// Fails on an empty set, an empty trajectory or a state/action out of range.
Result<FeatureExpectationEstimate> EmpiricalFeatureExpectations(
    const TabularMdp& mdp, const std::vector<Trajectory>& trajectories,
    const EmpiricalOptions& options);

/// Mean of Σ_t γ^t φ over `count` rollouts of `length` states (a Monte Carlo check of μ(π)).
Eigen::VectorXd MonteCarloFeatureExpectations(const TabularMdp& mdp, const Policy& policy,
                                              int count, int length, uint64_t seed);

/// Checks every state and action index against the MDP; the message names the trajectory and step.
Status ValidateTrajectories(const TabularMdp& mdp, const std::vector<Trajectory>& trajectories);

}  // namespace apprentice::engine
