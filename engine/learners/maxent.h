#pragma once
// Maximum Entropy IRL (Ziebart, Maas, Bagnell, Dey 2008, "Maximum Entropy Inverse Reinforcement
// Learning", AAAI, Algorithm 1 "expected edge frequency calculation") and maximum causal entropy
// IRL (Ziebart, Bagnell, Dey 2010, "Modeling Interaction via the Principle of Maximum Causal
// Entropy", ICML; discounted soft value iteration). Both ascend the demonstrations'
// log-likelihood with gradient ∇ = μ_D − μ_θ (Ziebart 2008 eq. 6; ALGORITHMS.md §5).
//
// kMaxEnt (2008), paths of at most T states ζ = (s_0, a_0, …, s_{T−1}) that stop on entering a
// terminal state, conditioned on their start: P(ζ | s_0) ∝ exp(θ·f_ζ) Π_t P(s_{t+1} | s_t, a_t),
// f_ζ = Σ_t φ(s_t) (undiscounted counts). Backward pass in log space with n = states to go:
//   logZ_1(s) = θ·φ(s) (or −∞ when paths must end at a terminal and s is not one);
//   logZ_n(s, a) = θ·φ(s) + log Σ_s' P(s'|s, a) exp(logZ_{n−1}(s')),  logZ_n(s) = logsumexp_a;
//   terminal g: logZ_n(g) = θ·φ(g) (counted once);  π_t(a|s) = exp(logZ_{T−t}(s, a) − logZ_{T−t}(s)).
// Forward pass: D_0 = the demonstrations' start distribution, D_{t+1}(s') = Σ_{s non-terminal}
// Σ_a D_t(s) π_t(a|s) P(s'|s, a); expected counts Σ_{t<T} D_t. On stochastic MDPs this is the
// 2008 paper's optimistic (non-causal) model.
//
// kMaxCausalEnt (2010): Q(s, a) = r(s, a) + γ Σ P V(s'), V = logsumexp_a Q, π = exp(Q − V), solved by
// soft value iteration warm-started from the previous iteration; μ_θ = (1−γ) Φᵀ d with d the exact
// discounted occupancy from the demonstrations' start distribution, and μ_D = (1−γ) × the
// discounted empirical feature counts (scaled, like Abbeel & Ng). With `visitation_horizon` L > 0
// the forward pass is instead Σ_{t<L} D_t (undiscounted, stationary π) against the first L states'
// counts — the "GPIRL" form bench/ref_irl.py uses.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "engine/learners/learner.h"
#include "engine/mdp.h"
#include "engine/trajectory.h"

namespace apprentice::learners {

enum class MaxEntVariant { kMaxEnt, kMaxCausalEnt };

/// The step rule on θ. kGradientAscent: θ ← θ + α∇. kAdam (Kingma & Ba 2015, β₁ = 0.9,
/// β₂ = 0.999, ε = 1e-8): θ ← θ + α m̂/(√v̂ + ε), robust to the features' scale.
enum class MaxEntOptimizer { kGradientAscent, kAdam };

/// How the causal variant solves the soft Bellman equation V = logsumexp_a (r + γ P V).
enum class SoftSolver {
  /// Soft policy iteration: evaluate π exactly ((I − γP_π)V = Σ_a π(r − log π), BiCGSTAB), then
  /// π ← softmax(Q(V)); Newton-like, a handful of evaluations. Same stopping rule as soft VI.
  kPolicyIteration,
  kValueIteration,  ///< engine::SolveSoftValueIteration (Gauss–Seidel), warm-started
};

struct MaxEntOptions {
  MaxEntVariant variant = MaxEntVariant::kMaxCausalEnt;
  MaxEntOptimizer optimizer = MaxEntOptimizer::kAdam;
  double learning_rate = 0.1;
  double gradient_tolerance = 1e-4;  ///< stop when ‖∇‖₂ ≤ this; > 0
  int max_iterations = 100;          ///< > 0
  int horizon = 0;            ///< kMaxEnt: T states per path; 0 = the longest demonstration
  bool require_terminal = false;  ///< kMaxEnt: only paths that end in a terminal state count
  int visitation_horizon = 0;     ///< kMaxCausalEnt: 0 = discounted occupancy; L > 0 see above
  double soft_vi_tolerance = 1e-6;  ///< kMaxCausalEnt: soft Bellman residual max|TV − V|
  SoftSolver soft_solver = SoftSolver::kPolicyIteration;
  Eigen::VectorXd initial_weights;  ///< empty: zeros
};

/// The backward and forward passes for one θ (exposed for tests and benchmarks).
struct MaxEntPass {
  Eigen::VectorXd expected;        ///< μ_θ (kMaxEnt: expected counts Φᵀ Σ D_t; causal: see above)
  Eigen::VectorXd visitation;      ///< Σ_t D_t (kMaxEnt, finite causal) or d (discounted)
  engine::TimeVaryingPolicy policy;  ///< kMaxEnt: π_0..π_{T−1} (the last is never used); causal: one
  Eigen::VectorXd log_partition;   ///< kMaxEnt: logZ_T(s); causal: soft V(s)
  Eigen::VectorXd values;          ///< causal: V, the next warm start
  PlannerStats stats;
};

/// A MaxEnt / max causal entropy learner over a tabular MDP with state features (and, for the
/// causal variant, state-action features). Iteration i evaluates θ_i (record: weights θ_i, mu
/// (1−γ)-scaled discounted μ of its policy, the run's units; objective "grad_norm" ‖μ_D − μ_θi‖₂ in
/// the variant's own units; extras {"log_likelihood", "step"}), then takes one
/// optimiser step. Thread contract: Learner's; the MDP must outlive the learner.
class MaxEntLearner final : public Learner {
 public:
  /// Fails on no demonstrations, states or actions out of range, all-zero demo features, a bad
  /// option, demonstrations that start where no admissible path exists (unreachable goal).
  static Result<std::unique_ptr<MaxEntLearner>> Create(const engine::TabularMdp& mdp,
                                                       std::vector<engine::Trajectory> demos,
                                                       MaxEntOptions options);

  std::string Name() const override;
  Result<std::shared_ptr<const IterationRecord>> Step(std::stop_token stop) override;
  bool Done() const override { return done_; }
  const std::vector<std::shared_ptr<const IterationRecord>>& History() const override {
    return history_;
  }
  /// θ of the last evaluated iteration and its policy (causal: stationary soft policy; kMaxEnt:
  /// π_0, the policy with the full horizon to go), λ = [1].
  LearnedResult Learned() const override;

  /// μ_D of the demonstrations, in this learner's convention.
  const Eigen::VectorXd& DemoFeatures() const { return mu_demo_; }
  /// The demonstrations' start distribution.
  const Eigen::VectorXd& Start() const { return start_; }
  /// One backward + forward pass at θ (warm-started from `warm` when sized).
  Result<MaxEntPass> Pass(const Eigen::VectorXd& theta, const Eigen::VectorXd& warm,
                          std::stop_token stop) const;
  /// The demonstrations' log-likelihood under a pass (kMaxEnt: Σ_i log P(ζ_i | s_0); causal:
  /// Σ_i Σ_t log π(a_t|s_t)), divided by the number of demonstrations.
  double LogLikelihood(const Eigen::VectorXd& theta, const MaxEntPass& pass) const;

 private:
  MaxEntLearner(const engine::TabularMdp& mdp, std::vector<engine::Trajectory> demos,
                MaxEntOptions options);
  const engine::TabularMdp& mdp_;
  std::vector<engine::Trajectory> demos_;
  MaxEntOptions options_;
  int horizon_ = 0;
  Eigen::VectorXd mu_demo_, start_, theta_, adam_m_, adam_v_, warm_;
  std::shared_ptr<const engine::Policy> last_policy_;
  Eigen::VectorXd last_theta_, last_mu_;
  bool converged_ = false;
  bool done_ = false;
  std::vector<std::shared_ptr<const IterationRecord>> history_;
};

}  // namespace apprentice::learners
