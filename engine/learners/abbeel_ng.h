#pragma once
// Abbeel & Ng 2004, "Apprenticeship Learning via Inverse Reinforcement Learning", ICML:
// the max-margin method (§3, eq. 10–12) and the projection method (§3.1), followed by the
// mixing step (§3: λ = argmin_{λ∈Δ} ‖μ_E − Σ λ_i μ^(i)‖₂, a policy drawn once at t = 0).
//
// Scaling: the learner uses the planner's μ as is and requires Scaled() (μ multiplied by
// (1−γ), every component in [0, 1]), so ε, t(i) and the distances are in the paper's units.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "engine/learners/learner.h"
#include "engine/learners/planner.h"

namespace apprentice::learners {

enum class AbbeelNgMethod { kMaxMargin, kProjection };

struct AbbeelNgOptions {
  AbbeelNgMethod method = AbbeelNgMethod::kProjection;
  double epsilon = 1e-3;   ///< stop when t(i) ≤ ε (scaled μ units); > 0
  int max_iterations = 30; ///< RL calls after π(0); > 0
  uint64_t seed = 0;       ///< seed of the random initial policy π(0)
  /// Projection: clamp the step c of μ̄ ← μ̄ + c (μ(i) − μ̄) to [0, 1], which keeps μ̄ a convex
  /// combination (λ ≥ 0). The paper's §3.1 does not clamp (μ̄ is the orthogonal projection of μ_E
  /// onto the line, and t(i) can only be smaller); its reproduction turns it off.
  bool clamp_step = true;
};

/// The two Abbeel & Ng learners. Iteration 0 draws the seeded random π(0) and evaluates μ(0);
/// iteration i ≥ 1 computes w(i), t(i), stops if t(i) ≤ ε, else plans π(i) for R = w(i)·φ and
/// evaluates μ(i). Records: weights w(i), objective "margin" t(i), mu μ(i), mu_bar (projection:
/// μ̄(i−1); max-margin: the hull point μ_E − z*), lambda (μ̄ = Σ λ_j μ(j)), extras {"c"}
/// (projection), {"mix_distance"} = min_{λ∈Δ} ‖μ_E − Σ λ_j μ(j)‖ over the policies so far.
/// Thread contract: Learner's (one thread); the planner must outlive the learner.
class AbbeelNgLearner final : public Learner {
 public:
  /// Checks the inputs: μ_E finite, sized like the planner's features, not all zero, scaled
  /// planner, ε > 0, budget > 0.
  static Result<std::unique_ptr<AbbeelNgLearner>> Create(Planner& planner,
                                                         Eigen::VectorXd mu_expert,
                                                         AbbeelNgOptions options);

  std::string Name() const override;
  Result<std::shared_ptr<const IterationRecord>> Step(std::stop_token stop) override;
  bool Done() const override { return done_; }
  const std::vector<std::shared_ptr<const IterationRecord>>& History() const override {
    return history_;
  }
  /// The mixing QP's λ over π(0..n) (exact, Wolfe's method), its μ_mix, and the closest single
  /// policy.
  LearnedResult Learned() const override;

 private:
  AbbeelNgLearner(Planner& planner, Eigen::VectorXd mu_expert, AbbeelNgOptions options);
  Planner& planner_;
  Eigen::VectorXd mu_expert_;
  AbbeelNgOptions options_;
  std::vector<std::shared_ptr<const engine::Policy>> policies_;
  std::vector<Eigen::VectorXd> mus_;
  Eigen::VectorXd mu_bar_;   // projection: μ̄(i−1)
  Eigen::VectorXd lambda_;   // projection: μ̄ = Σ λ_j μ(j)
  Eigen::VectorXd last_w_;
  bool converged_ = false;
  bool done_ = false;
  std::vector<std::shared_ptr<const IterationRecord>> history_;
};

/// λ* = argmin_{λ∈Δ} ‖μ_E − Σ λ_j μ_j‖₂ (exact), returned with the distance. Fails on an empty set.
struct Mixture {
  Eigen::VectorXd lambda;
  Eigen::VectorXd mu_mix;
  double distance = 0.0;
};
Result<Mixture> MixFeatureExpectations(const std::vector<Eigen::VectorXd>& mus,
                                       const Eigen::VectorXd& mu_expert);

/// Common input checks of μ_E against a planner; the message says what is wrong.
Status CheckExpertFeatures(const Planner& planner, const Eigen::VectorXd& mu_expert);

}  // namespace apprentice::learners
