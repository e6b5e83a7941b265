#pragma once
// The highway's learners::Planner: the engine's TabularPlanner over the discretised MDP (mdp.h)
// for every best response, with Evaluate (μ of an arbitrary policy, e.g. Abbeel & Ng's random
// π(0)) by BiCGSTAB on the occupancy system (I − γP_πᵀ)d = D to a relative residual of 1e-13, as
// the TabularPlanner's own solves do: the engine's Evaluate factorises the 29,376-state system by
// sparse LU, which fills in and takes minutes here. Thread contract: Planner's.

#include <memory>

#include "engine/learners/tabular_planner.h"

namespace apprentice::tasks::highway {

class HighwayPlanner final : public learners::Planner {
 public:
  explicit HighwayPlanner(const engine::TabularMdp& mdp) : mdp_(mdp), inner_(mdp) {}
  const std::vector<std::string>& FeatureNames() const override { return inner_.FeatureNames(); }
  double Gamma() const override { return inner_.Gamma(); }
  bool Scaled() const override { return inner_.Scaled(); }
  Result<learners::BestResponse> Solve(const Eigen::VectorXd& w, std::stop_token stop) override {
    return inner_.Solve(w, std::move(stop));
  }
  Result<learners::BestResponse> SolveLossAugmented(const Eigen::VectorXd& w, const Eigen::VectorXd& state_loss,
                                                    std::stop_token stop) override {
    return inner_.SolveLossAugmented(w, state_loss, std::move(stop));
  }
  Result<learners::LossAugmentation> MmpLoss(const std::vector<engine::Trajectory>* demonstrations,
                                             double loss_weight) const override {
    return inner_.MmpLoss(demonstrations, loss_weight);
  }
  Result<Eigen::VectorXd> Evaluate(const engine::Policy& policy) override;
  engine::Policy RandomBehaviour(uint64_t seed) const override { return inner_.RandomBehaviour(seed); }
  const engine::TabularMdp* Mdp() const override { return &mdp_; }

 private:
  const engine::TabularMdp& mdp_;
  learners::TabularPlanner inner_;
};

}  // namespace apprentice::tasks::highway
