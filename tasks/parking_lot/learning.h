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
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/learners/mmp.h"
#include "engine/learners/planner.h"
#include "engine/learners/registry.h"
#include "tasks/parking_lot/car.h"
#include "tasks/parking_lot/planner.h"

namespace apprentice::tasks::parking {

/// "nice", "sloppy", "reverse" (don't mind reverse).
const std::vector<std::string>& StyleNames();
/// The hidden cost weights of a shipped style (README "Styles"); empty for an unknown name.
Eigen::VectorXd StyleCost(const std::string& style);

/// Plans each goal of the lot under the style's cost and drives the plan with the Box2D car in
/// `drive_lot` (nullptr: the planner's lot; pass the real lot when planning with a margin, see
/// WithCarMargin). Fails when a goal cannot be planned.
Result<std::vector<Demonstration>> RecordStyle(const LotPlanner& planner, const std::string& style,
                                               const PlannerOptions& options, const Lot* drive_lot = nullptr);

/// The lot with the car grown by `margin` metres on every side (planning demonstrations that the
/// scripted driver's tracking error cannot make touch anything).
Lot WithCarMargin(const Lot& lot, double margin);

/// μ_E: the mean over demonstrations of φ(demonstration.ToPath()).
Eigen::VectorXd DemonstrationFeatures(const FeatureMap& map, const std::vector<Demonstration>& demos);

/// The planner's cost for a learner's reward weights: max(0, −w), length at least `length_floor`.
Eigen::VectorXd CostFromReward(const Eigen::VectorXd& w, double length_floor = 1e-3);

/// One planned behaviour: a path per goal. Thread contract: a value.
struct PlannedBehaviour {
  Eigen::VectorXd cost;               ///< c the planner minimised
  std::vector<PlanResult> plans;      ///< one per goal, in goal order
  Eigen::VectorXd mu;                 ///< mean of plans[g].features
  double loss = 0.0;                  ///< loss-augmented plans: mean of plans[g].loss; else 0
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
  /// Maximum Margin Planning's loss-augmented plan. The parking lot is not tabular: its loss is
  /// path-level, the DemonstrationLoss of each goal's plan against that goal's demonstration (set
  /// by SetDemonstrations; an Error before). `state_loss` is empty (loss weight ℓ = 1) or holds
  /// one value, ℓ ≥ 0: the loss per normalised metre driven farther than the band from the
  /// demonstration. Each goal is planned under c − ℓ·loss with c = CostFromReward(w) and
  /// c_length raised to at least ℓ + 10⁻³ (so every step still costs > 0, as cost planners
  /// need), and the plain plan under c is kept instead where it scores better under c − ℓ·loss
  /// (neither search is exact); the result's `loss` is ℓ · the mean loss over the goals,
  /// `value` = w·μ + loss.
  Result<learners::BestResponse> SolveLossAugmented(const Eigen::VectorXd& w, const Eigen::VectorXd& state_loss,
                                                    std::stop_token stop) override;
  /// Maximum Margin Planning's loss here (Planner::MmpLoss): `state_loss` = {ℓ} for
  /// SolveLossAugmented, with ℓ = `loss_weight`, and the projection onto the rewards a cost
  /// planner can take under it (MmpFeasibleRewards). `demonstrations` is ignored: the loss is
  /// measured against the lot's demonstrations given to SetDemonstrations (an Error before, or on
  /// ℓ < 0).
  Result<learners::LossAugmentation> MmpLoss(const std::vector<engine::Trajectory>* demonstrations,
                                             double loss_weight) const override;
  /// The lot's demonstrations for the loss (at least one per goal; the first of each goal is
  /// used) and the band's half width (m). Fails when a goal has no demonstration.
  Status SetDemonstrations(const std::vector<Demonstration>& demos, double band = 1.5);
  Result<Eigen::VectorXd> Evaluate(const engine::Policy& policy) override;
  /// Plans under a seeded random cost (every c_k uniform in [0, 1], c_length ≥ 0.1).
  engine::Policy RandomBehaviour(uint64_t seed) const override;

  /// The behaviours planned so far (index = the policy's action).
  const std::vector<PlannedBehaviour>& Behaviours() const { return behaviours_; }
  /// Plans every goal under cost c (the same as Solve, but with a cost instead of a reward); with
  /// loss_weight > 0, under c − loss_weight·loss (SetDemonstrations first).
  Result<PlannedBehaviour> PlanAll(const Eigen::VectorXd& c, double loss_weight = 0.0) const;

 private:
  Result<int> Add(const Eigen::VectorXd& c, double loss_weight = 0.0) const;
  const LotPlanner& planner_;
  PlannerOptions options_;
  std::vector<DemonstrationLoss> losses_;  // one per goal
  mutable std::vector<PlannedBehaviour> behaviours_;
  mutable std::string last_error_;
};

}  // namespace apprentice::tasks::parking

namespace apprentice::tasks::parking {

/// The learner of the style experiment.
enum class StyleLearner { kProjection, kMmp };

/// The style experiment's planner: hybrid A* with the defaults, every spot parked either way round
/// (PlannerOptions::either_end), so a style may back into a spot.
PlannerOptions StylePlannerOptions();

/// The style experiment's budget. Thread contract: a value.
struct StyleExperimentOptions {
  StyleLearner learner = StyleLearner::kProjection;
  int learner_iterations = 20;     ///< Abbeel & Ng projection iterations after π(0); MMP steps
  double epsilon = 1e-3;           ///< the projection method's stopping margin
  PlannerOptions learn_planner = StylePlannerOptions();  ///< the RL step's budget in the training lot
  PlannerOptions test_planner = StylePlannerOptions();   ///< planning in the test lots
  uint64_t seed = 1;               ///< π(0)'s random cost
  double mmp_rate = 1.0;           ///< MMP: α_t = rate/√t
  double mmp_regularization = 0.01;  ///< MMP: λ
  double mmp_loss = 0.1;           ///< MMP: ℓ, loss per normalised metre off the demonstration
  double mmp_band = 1.5;           ///< MMP: the demonstration band's half width (m)
  bool mmp_per_feature_steps = false;  ///< MMP: AdaGrad's per-feature steps (MmpOptions::per_feature_steps)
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

/// One training lot of Maximum Margin Planning: its planner and its demonstrations.
struct TrainingLot {
  const LotPlanner* planner = nullptr;
  std::vector<Demonstration> demos;
};

/// Maximum Margin Planning's options in the parking lot: α_t = rate/√t, λ, the iteration budget,
/// and the projection onto the rewards a cost planner can take under loss ℓ per normalised metre
/// (w ≤ 0, w_length ≤ −ℓ − 10⁻³), where the loss-augmented plan is the exact best response.
learners::MmpOptions ParkingMmpOptions(double rate, double regularization, int iterations, double loss);
/// That projection alone: w ↦ min(w, 0) with w_length ≤ −ℓ − 10⁻³.
std::function<Eigen::VectorXd(const Eigen::VectorXd&)> MmpFeasibleRewards(double loss);

/// What the parking lot offers the learners: no tabular MDP, loss-augmented planning
/// (ParkingLotPlanner::MmpLoss), and features that are all costs (so no MWAL).
learners::Capabilities ParkingCapabilities();
/// The engine's learners as the parking lot adjusts them: projection first (the style
/// experiment's learner), and MMP with the style experiment's defaults (rate 1, so α_t = 1/√t, λ
/// 0.01) and its loss ℓ as a parameter "loss" (0.1 per normalised metre farther than 1.5 m from
/// the demonstration of that goal), so the registry builds the same MmpOptions as
/// ParkingMmpOptions.
learners::LearnerRegistry ParkingLearners();
/// ParkingLearners().Offered(ParkingCapabilities()): projection, max-margin, mmp.
std::vector<learners::LearnerInfo> ParkingOfferedLearners();

/// Maximum Margin Planning (engine/learners/mmp.h) across several training lots sharing one w,
/// then the test lots under the learned cost. The report's training numbers are the first lot's;
/// mix_distance = distance (MMP returns one behaviour).
Result<StyleReport> LearnStyleMmp(const std::vector<TrainingLot>& training, const std::string& style,
                                  const std::vector<const LotPlanner*>& tests,
                                  const StyleExperimentOptions& options);

/// Learns from `demos` (recorded in `training`'s lot) with Abbeel & Ng's projection method, then
/// plans each test lot under the learned cost (and under the style's hidden cost, for reference).
Result<StyleReport> LearnStyle(const LotPlanner& training, const std::string& style,
                               const std::vector<Demonstration>& demos,
                               const std::vector<const LotPlanner*>& tests,
                               const StyleExperimentOptions& options);

}  // namespace apprentice::tasks::parking
