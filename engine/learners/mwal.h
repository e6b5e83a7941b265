#pragma once
// MWAL (Syed & Schapire 2007, "A Game-Theoretic Approach to Apprenticeship Learning", NIPS,
// Algorithm 1 "Multiplicative Weights for Apprenticeship Learning"; ALGORITHMS.md §6).
//
// With scaled feature expectations (μ ← (1−γ)μ, in [0, 1] for φ ∈ [0, 1]) the paper's
// G_i = ((1−γ)(μ_i − E_i) + 2)/4 becomes G_i = (μ_i − E_i + 2)/4 ∈ [1/4, 3/4]:
//   β = 1/(1 + sqrt(2 ln k / T)),  W = 1;
//   for t = 1..T: w_t = W/ΣW;  π_t = optimal for R = w_t·φ;  W_i ← W_i β^{G_i(t)}  (kept as log W).
// Output: the uniform mixture of π_1..π_T, drawn once at t = 0. Features must be non-negative and
// "more is better" (the expert is matched from above on every feature, so MWAL can beat a bad one).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "engine/learners/learner.h"
#include "engine/learners/planner.h"

namespace apprentice::learners {

struct MwalOptions {
  int iterations = 100;  ///< T (fixes β); > 0
};

/// Record: weights w_t, mu μ_t, objective "min_gap" min_i(mean_{s≤t} μ_s,i − E_i), extras
/// {"wG" = w_t·G(t), "beta"}, lambda (uniform over π_1..π_t). Thread contract: Learner's.
class MwalLearner final : public Learner {
 public:
  /// Fails on a bad μ_E (see CheckExpertFeatures), an unscaled planner, T ≤ 0, k < 2.
  static Result<std::unique_ptr<MwalLearner>> Create(Planner& planner, Eigen::VectorXd mu_expert,
                                                     MwalOptions options);
  std::string Name() const override { return "mwal"; }
  Result<std::shared_ptr<const IterationRecord>> Step(std::stop_token stop) override;
  bool Done() const override { return static_cast<int>(history_.size()) >= options_.iterations; }
  const std::vector<std::shared_ptr<const IterationRecord>>& History() const override {
    return history_;
  }
  /// The uniform mixture of π_1..π_t; weights: the last w_t.
  LearnedResult Learned() const override;
  /// β of the run.
  double Beta() const { return beta_; }

 private:
  MwalLearner(Planner& planner, Eigen::VectorXd mu_expert, MwalOptions options);
  Planner& planner_;
  Eigen::VectorXd mu_expert_;
  MwalOptions options_;
  double beta_ = 0.0;
  Eigen::VectorXd log_w_;
  Eigen::VectorXd mu_sum_;
  Eigen::VectorXd last_w_;
  std::vector<std::shared_ptr<const engine::Policy>> policies_;
  std::vector<Eigen::VectorXd> mus_;
  std::vector<std::shared_ptr<const IterationRecord>> history_;
};

}  // namespace apprentice::learners
