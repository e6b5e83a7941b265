#pragma once
// The best response on a TabularMdp: value iteration (Gauss–Seidel, warm-started from the
// previous call's values) and exact feature expectations of the greedy policy (sparse LU).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/learners/planner.h"
#include "engine/mdp.h"

namespace apprentice::learners {

struct TabularPlannerOptions {
  double tolerance = 1e-8;  ///< Bellman residual at which value iteration stops
  /// Multiply μ (and values, losses) by (1−γ): Abbeel & Ng's convention, μ ∈ [0, 1]^k.
  bool scale = true;
  /// Plan with w/‖w‖₂ (the greedy policy is invariant to positive scaling); keeps the tie
  /// tolerance meaningful when w is tiny (the projection method's w = μ_E − μ̄ → 0).
  bool normalize = true;
  bool warm_start = true;  ///< start each solve from the previous solve's values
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
};

}  // namespace apprentice::learners
