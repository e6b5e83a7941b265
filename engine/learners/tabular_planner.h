#pragma once
// The best response on a TabularMdp: policy iteration (or value iteration), warm-started from the
// previous call, and the greedy policy's feature expectations from its discounted occupancy
// (BiCGSTAB on (I − γP_πᵀ)d = D to a relative residual of 1e-13).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/learners/planner.h"
#include "engine/mdp.h"

namespace apprentice::learners {

/// How the planner solves for the optimal policy.
enum class PlannerMethod {
  /// Howard's policy iteration warm-started from the previous call's policy: exact evaluation of
  /// each policy by BiCGSTAB on (I − γP_π)V = r_π (relative residual 1e-3 or 1e-7 while it changes,
  /// 1e-13 to confirm the last one), greedy improvement
  /// that switches an action only when it gains more than the tie tolerance, until stable.
  /// Converges in a handful of evaluations when w changes little between calls.
  kPolicyIteration,
  /// Gauss–Seidel value iteration warm-started from the previous call's values.
  kValueIteration,
};

struct TabularPlannerOptions {
  PlannerMethod method = PlannerMethod::kPolicyIteration;
  double tolerance = 1e-8;  ///< value iteration: Bellman residual at which it stops
  /// Multiply μ (and values, losses) by (1−γ): Abbeel & Ng's convention, μ ∈ [0, 1]^k.
  bool scale = true;
  /// Plan with w/‖w‖₂ (the greedy policy is invariant to positive scaling); keeps the tie
  /// tolerance meaningful when w is tiny (the projection method's w = μ_E − μ̄ → 0).
  bool normalize = true;
  /// Start each solve from the previous solve's policy, values and occupancy (false: every solve
  /// cold, from π = action 0 and V = 0; the results agree to round-off, tested).
  bool warm_start = true;
};

/// Planner over a tabular MDP. Thread contract: not thread safe (warm-start state); the MDP is
/// shared read-only and must outlive the planner.
class TabularPlanner final : public Planner {
 public:
  TabularPlanner(const engine::TabularMdp& mdp, TabularPlannerOptions options = {});

  const std::vector<std::string>& FeatureNames() const override { return mdp_.feature_names; }
  double Gamma() const override { return mdp_.gamma; }
  bool Scaled() const override { return options_.scale; }
  Result<BestResponse> Solve(const Eigen::VectorXd& w, std::stop_token stop) override;
  Result<BestResponse> SolveLossAugmented(const Eigen::VectorXd& w,
                                          const Eigen::VectorXd& state_loss,
                                          std::stop_token stop) override;
  /// The lecture's structured margin (DisagreementLoss: `loss_weight` for each action in an
  /// observed state that no demonstration takes there); every reward is feasible (no projection).
  /// Ratliff et al.'s "off the demonstrated states" loss is OffPathLoss (MMP's margin=off-path).
  /// SolveLossAugmented takes either: S entries (per state) or S·A (per state-action). Fails
  /// without demonstrations or on a negative or non-finite weight.
  Result<LossAugmentation> MmpLoss(const std::vector<engine::Trajectory>* demonstrations,
                                   double loss_weight) const override;
  Result<Eigen::VectorXd> Evaluate(const engine::Policy& policy) override;
  engine::Policy RandomBehaviour(uint64_t seed) const override;
  const engine::TabularMdp* Mdp() const override { return &mdp_; }

 private:
  Result<BestResponse> SolveWith(const Eigen::VectorXd& w, const Eigen::VectorXd* state_loss,
                                 std::stop_token stop);
  const engine::TabularMdp& mdp_;
  TabularPlannerOptions options_;
  Eigen::VectorXd warm_;       // values of the last plain solve
  Eigen::VectorXd warm_loss_;  // values of the last loss-augmented solve
  std::vector<engine::ActionId> warm_policy_, warm_policy_loss_;
  Eigen::VectorXd warm_d_;     // the last occupancy (initial guess of the next solve)
};

}  // namespace apprentice::learners
