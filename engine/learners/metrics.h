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
  double policy_agreement = 0.0;  ///< fraction of states where the learned behaviour's action is
                                  ///< optimal under w* (definition in docs/learners.md)
};

/// `true_weights` may be empty (unknown). `scaled`: μ_E and the learner's μ are multiplied by
/// (1−γ). Fails when the learned result holds no policy or does not match the MDP.
Result<LearnedMetrics> ComputeMetrics(const engine::TabularMdp& mdp, const Eigen::VectorXd& mu_expert,
                                      const LearnedResult& learned,
                                      const Eigen::VectorXd& true_weights, bool scaled);

}  // namespace apprentice::learners
