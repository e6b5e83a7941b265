#pragma once
// Maximum Margin Planning (Ratliff, Bagnell, Zinkevich 2006, "Maximum Margin Planning", ICML),
// with rewards instead of costs. For training worlds i = 1..n, each with its own planner,
// demonstration feature expectations μ_i and per-state loss l_i ≥ 0 (0 on the demonstrated states),
// the regularised hinge objective (the paper's eq. 3 with slack eliminated; λ = 1/C):
//   c(w) = (1/n) Σ_i β_i [max_π (w·μ(π) + l_i·d(π)) − w·μ_i] + (λ/2)‖w‖²,
// minimised by subgradient steps (the paper's §3.1 "optimization"):
//   (1) loss-augmented plan π*_i = argmax_π (w·φ + l_i) (the planner's SolveLossAugmented),
//   (2) g = (1/n) Σ_i β_i (μ(π*_i) − μ_i) + λ w,
//   (3) w ← P(w − α_t g),  α_t = rate / √t, P an optional projection (t = 1, 2, …; diminishing, so the iterates approach the
//       optimum; a subgradient method is not monotone, so the best w so far is kept).
// μ, d and the losses are in the planner's scaling ((1−γ) when Scaled()).

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/learners/learner.h"
#include "engine/learners/planner.h"
#include "engine/trajectory.h"

namespace apprentice::learners {

/// One training world. The planner must outlive the learner. Thread contract: a value.
struct MmpWorld {
  Planner* planner = nullptr;
  Eigen::VectorXd mu_expert;   ///< μ_i of its demonstrations (planner's scaling)
  Eigen::VectorXd state_loss;  ///< l_i ≥ 0 per state (S) or per state-action (S·A); 0 on the demonstration
  double beta = 1.0;           ///< β_i > 0
};

/// l(s) = `value` off the states any demonstration visits, 0 on them (Ratliff et al.'s loss).
Eigen::VectorXd OffPathLoss(int num_states, const std::vector<engine::Trajectory>& demos,
                            double value = 1.0);

/// The lecture's structured margin m(π*, π) = the number of states in which π* was observed and in
/// which π and π* disagree, as a state-action loss (S·A entries, index s·A + a): l(s, a) = `value`
/// when some demonstration is in s and no demonstration takes a there, else 0. The loss-augmented
/// plan charges it per visit (l·d(π), linear in the occupancy as Ratliff et al.'s eq. 3 needs), so
/// the demonstrations' own loss is 0 and every other action in an observed state costs the margin.
Eigen::VectorXd DisagreementLoss(int num_states, int num_actions, const std::vector<engine::Trajectory>& demos,
                                 double value = 1.0);

struct MmpOptions {
  double regularization = 0.01;  ///< λ ≥ 0 (the paper's slack weight C = 1/λ)
  double rate = 0.1;             ///< r in α_t = r/√t; > 0
  int max_iterations = 100;      ///< > 0
  Eigen::VectorXd initial_weights;  ///< empty: zeros
  /// AdaGrad's per-feature steps (Duchi, Hazan & Singer 2011): w_j ← w_j − rate·g_j / √(Σ_s g_{s,j}²),
  /// so a feature whose subgradient is much larger than the others' does not own every step
  /// (the parking lot's curvature change). false: the plain α_t = rate/√t step of the paper.
  bool per_feature_steps = false;
  /// Optional projection onto the feasible weights, applied to the initial weights and after
  /// every step (the paper's step 3, e.g. non-positive rewards for features that are costs).
  /// Empty: none.
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> projection;
};

/// Record: weights w_t (before the step), mu (mean μ(π*_i) over the worlds), objective
/// "objective" c(w_t), extras {"hinge" (mean βζ), "alpha", "grad_norm", "margins_met" (1 when every
/// hinge is ≤ 1e-9)}. Thread contract: Learner's.
class MmpLearner final : public Learner {
 public:
  /// Fails on no worlds, mismatched sizes, negative losses, NaN, bad options.
  static Result<std::unique_ptr<MmpLearner>> Create(std::vector<MmpWorld> worlds, MmpOptions options);

  std::string Name() const override { return "mmp"; }
  Result<std::shared_ptr<const IterationRecord>> Step(std::stop_token stop) override;
  bool Done() const override { return done_; }
  const std::vector<std::shared_ptr<const IterationRecord>>& History() const override {
    return history_;
  }
  /// The best w seen (lowest c(w)) and the first world's greedy policy under it.
  LearnedResult Learned() const override;

 private:
  MmpLearner(std::vector<MmpWorld> worlds, MmpOptions options);
  Eigen::VectorXd g_squared_;  ///< Σ_s g_s², per feature (per_feature_steps)
  std::vector<MmpWorld> worlds_;
  MmpOptions options_;
  Eigen::VectorXd w_, best_w_;
  double best_objective_ = 0.0;
  std::shared_ptr<const engine::Policy> best_policy_;
  Eigen::VectorXd best_mu_;
  bool done_ = false;
  bool margins_met_ = false;
  std::vector<std::shared_ptr<const IterationRecord>> history_;
};

}  // namespace apprentice::learners
