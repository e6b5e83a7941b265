#pragma once
// How well a learned behaviour matches the demonstrations and, when the true reward is known, the
// expert (the workbench's Compare view and `apprentice evaluate`): feature-expectation distance
// (L2, L∞), expected value difference under the true weights, and policy agreement.

#include <Eigen/Core>

#include "engine/learners/learner.h"
#include "engine/mdp.h"
#include "engine/result.h"

namespace apprentice::learners {

/// Thread contract: a value.
struct LearnedMetrics {
  double mu_distance_l2 = 0.0;    ///< ‖μ_E − μ_mix‖₂ (scaled as μ_E)
  double mu_distance_linf = 0.0;  ///< ‖μ_E − μ_mix‖∞
  bool has_truth = false;         ///< the fields below are set only with true weights
  double value_expert = 0.0;      ///< w*·μ(π*) of the optimal policy under w*
  double value_learned = 0.0;     ///< w*·μ_mix of the learned behaviour (exact evaluation)
  double value_difference = 0.0;  ///< value_expert − value_learned (≥ 0 up to solver tolerance)
  /// The probability that the learned behaviour acts optimally under w* (within τ on Q*) at a
  /// state drawn from the expert's normalised discounted visitation (terminal states left out):
  /// Σ_s d_E(s) Σ_j λ_j Σ_{a: Q*(s,a) ≥ max Q*(s,·) − τ} π_j(a|s) / Σ_s d_E(s). For a mixture
  /// (drawn once at t = 0) this is the λ-weighted agreement of its components; for a stochastic
  /// policy, its probability mass on optimal actions. τ = max(1e-8, 4·VI error bound).
  /// Details in docs/learners.md.
  double policy_agreement = 0.0;
  Eigen::VectorXd mu_mix;      ///< Σ λ_j μ(π_j), recomputed exactly (scaled as μ_E)
  Eigen::VectorXd mu_optimal;  ///< μ(π*) of the optimal policy under w*; empty without truth
};

/// `true_weights` may be empty (unknown). `scaled`: μ_E and the learner's μ are multiplied by
/// (1−γ) (the values too). μ of every component is recomputed exactly (engine::FeatureExpectations);
/// the optimal policy comes from value iteration at tolerance 1e-10. Fails when the learned result
/// holds no policy, its λ is not on the simplex or does not match the policies, or a size does not
/// match the MDP (policies, μ_E, true weights).
Result<LearnedMetrics> ComputeMetrics(const engine::TabularMdp& mdp, const Eigen::VectorXd& mu_expert,
                                      const LearnedResult& learned,
                                      const Eigen::VectorXd& true_weights, bool scaled);

}  // namespace apprentice::learners
