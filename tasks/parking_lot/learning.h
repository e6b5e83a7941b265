#pragma once
// The parking lot as the learners see it (engine/learners/planner.h): μ of a behaviour is the mean
// feature vector φ of its paths to the lot's goal spots (one plan per goal), and the "RL step" is
// the OMPL planner under the cost the learner's reward implies. Also the three driving styles the
// task ships (hidden cost weights, scripted Box2D demonstrations) and the expert's μ_E.
//
// Reward and cost: the learners maximise w·μ; every feature is a cost (more is worse), so the
// planner minimises c·φ with c = max(0, −w) and c_length ≥ length_floor. That is the exact best
// response whenever w ≤ 0 and w_length ≤ −length_floor, and a projection of it onto the costs a
// planner can minimise otherwise (a positive weight would ask for an infinitely long path).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "engine/learners/planner.h"
#include "tasks/parking_lot/car.h"
#include "tasks/parking_lot/planner.h"

namespace apprentice::tasks::parking {

/// "nice", "sloppy", "reverse" (don't mind reverse).
const std::vector<std::string>& StyleNames();
/// The hidden cost weights of a shipped style (README "Styles"); empty for an unknown name.
Eigen::VectorXd StyleCost(const std::string& style);

/// Plans each goal of the lot under the style's cost and drives the plan with the Box2D car.
/// Fails when a goal cannot be planned.
Result<std::vector<Demonstration>> RecordStyle(const LotPlanner& planner, const std::string& style,
                                               const PlannerOptions& options);

/// μ_E: the mean over demonstrations of φ(demonstration.ToPath()).
Eigen::VectorXd DemonstrationFeatures(const FeatureMap& map, const std::vector<Demonstration>& demos);

/// The planner's cost for a learner's reward weights: max(0, −w), length at least `length_floor`.
Eigen::VectorXd CostFromReward(const Eigen::VectorXd& w, double length_floor = 1e-3);

/// One planned behaviour: a path per goal. Thread contract: a value.
struct PlannedBehaviour {
  Eigen::VectorXd cost;               ///< c the planner minimised
  std::vector<PlanResult> plans;      ///< one per goal, in goal order
  Eigen::VectorXd mu;                 ///< mean of plans[g].features
};

/// learners::Planner over one lot. A behaviour is an engine::Policy with one state whose action
/// is the index of a PlannedBehaviour kept here. Gamma() is 0 and Scaled() true: μ is the mean of
/// normalised path features (no discounting). Thread contract: Planner's (one learner thread).
class ParkingLotPlanner final : public learners::Planner {
 public:
  /// `planner` must outlive this object.
  ParkingLotPlanner(const LotPlanner& planner, PlannerOptions options);

  const std::vector<std::string>& FeatureNames() const override;
  double Gamma() const override { return 0.0; }
  bool Scaled() const override { return true; }
  Result<learners::BestResponse> Solve(const Eigen::VectorXd& w, std::stop_token stop) override;
  /// Maximum Margin Planning needs a loss over the demonstration; not offered for the parking lot
  /// yet: returns an Error saying so.
  Result<learners::BestResponse> SolveLossAugmented(const Eigen::VectorXd& w, const Eigen::VectorXd& state_loss,
                                                    std::stop_token stop) override;
  Result<Eigen::VectorXd> Evaluate(const engine::Policy& policy) override;
  /// Plans under a seeded random cost (every c_k uniform in [0, 1], c_length ≥ 0.1).
  engine::Policy RandomBehaviour(uint64_t seed) const override;

  /// The behaviours planned so far (index = the policy's action).
  const std::vector<PlannedBehaviour>& Behaviours() const { return behaviours_; }
  /// Plans every goal under cost c (the same as Solve, but with a cost instead of a reward).
  Result<PlannedBehaviour> PlanAll(const Eigen::VectorXd& c) const;

 private:
  Result<int> Add(const Eigen::VectorXd& c) const;
  const LotPlanner& planner_;
  PlannerOptions options_;
  mutable std::vector<PlannedBehaviour> behaviours_;
  mutable std::string last_error_;
};

}  // namespace apprentice::tasks::parking

namespace apprentice::tasks::parking {

/// The style experiment's budget. Thread contract: a value.
struct StyleExperimentOptions {
  int learner_iterations = 20;     ///< Abbeel & Ng projection iterations after π(0)
  double epsilon = 1e-3;           ///< the projection method's stopping margin
  PlannerOptions learn_planner;    ///< the RL step's budget in the training lot
  PlannerOptions test_planner;     ///< planning in the test lots
  uint64_t seed = 1;               ///< π(0)'s random cost
};

/// One test lot's plan under the learned cost, beside the hidden style cost's own plan there.
struct TestLotPlan {
  std::string lot;
  Result<PlannedBehaviour> learned{Error{"not planned"}};
  Result<PlannedBehaviour> expert{Error{"not planned"}};
};

/// What learning one style produced. Thread contract: a value.
struct StyleReport {
  std::string style;
  Eigen::VectorXd mu_demo;          ///< μ_E of the training-lot demonstrations
  Eigen::VectorXd weights;          ///< the w of the behaviour closest to μ_E
  Eigen::VectorXd cost;             ///< the planner cost of that behaviour
  Eigen::VectorXd mu_learned;       ///< its μ in the training lot
  double distance = 0.0;            ///< ‖μ_E − μ_learned‖
  double mix_distance = 0.0;        ///< min over the mixture of the behaviours found
  int iterations = 0;               ///< learner iterations run
  double seconds = 0.0;             ///< the learning run's wall time
  std::vector<TestLotPlan> tests;
};

/// Learns from `demos` (recorded in `training`'s lot) with Abbeel & Ng's projection method, then
/// plans each test lot under the learned cost (and under the style's hidden cost, for reference).
Result<StyleReport> LearnStyle(const LotPlanner& training, const std::string& style,
                               const std::vector<Demonstration>& demos,
                               const std::vector<const LotPlanner*>& tests,
                               const StyleExperimentOptions& options);

}  // namespace apprentice::tasks::parking
