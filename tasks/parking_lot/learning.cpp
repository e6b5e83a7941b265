#include "tasks/parking_lot/learning.h"

#include <chrono>
#include <cmath>

#include "engine/rng.h"

namespace apprentice::tasks::parking {

const std::vector<std::string>& StyleNames() {
  static const std::vector<std::string> kNames{"nice", "sloppy", "reverse"};
  return kNames;
}

PlannerOptions StylePlannerOptions() {
  PlannerOptions o;
  o.either_end = true;
  return o;
}

Eigen::VectorXd StyleCost(const std::string& style) {
  // length, reverse_length, cusps, curvature, curvature_change, proximity, misalignment, against_lane
  Eigen::VectorXd c(kNumFeatures);
  if (style == "nice") {
    c << 1.0, 20.0, 2.0, 0.3, 0.3, 2.0, 2.0, 4.0;
  } else if (style == "sloppy") {
    c << 1.0, 5.0, 0.2, 0.0, 0.0, 0.3, 0.0, 0.0;
  } else if (style == "reverse") {
    c << 1.0, 0.0, 0.3, 0.2, 0.2, 1.5, 0.5, 0.0;
  } else {
    return {};
  }
  return c;
}

Result<std::vector<Demonstration>> RecordStyle(const LotPlanner& planner, const std::string& style,
                                               const PlannerOptions& options, const Lot* drive_lot) {
  const Eigen::VectorXd c = StyleCost(style);
  if (c.size() == 0) return Error{"unknown driving style \"" + style + "\" (nice, sloppy or reverse)"};
  const Lot& lot = drive_lot ? *drive_lot : planner.lot();
  std::vector<Demonstration> demos;
  for (int g = 0; g < static_cast<int>(lot.goals.size()); ++g) {
    PlannerOptions opt = options;
    opt.goal = g;
    Result<PlanResult> plan = planner.Plan(c, opt);
    if (!plan) return plan.error();
    if (plan->status != PlanStatus::kOk) return Error{style + ": " + plan->message};
    demos.push_back(DriveAlong(lot, plan->path, style, g));
  }
  return demos;
}

Lot WithCarMargin(const Lot& lot, double margin) {
  Lot out = lot;
  out.car.length += 2 * margin;
  out.car.width += 2 * margin;
  return out;
}

Eigen::VectorXd DemonstrationFeatures(const FeatureMap& map, const std::vector<Demonstration>& demos) {
  Eigen::VectorXd mu = Eigen::VectorXd::Zero(kNumFeatures);
  for (const Demonstration& d : demos) mu += map.Compute(d.ToPath());
  return demos.empty() ? mu : Eigen::VectorXd(mu / static_cast<double>(demos.size()));
}

Eigen::VectorXd CostFromReward(const Eigen::VectorXd& w, double length_floor) {
  Eigen::VectorXd c = (-w).cwiseMax(0.0);
  c[kLength] = std::max(c[kLength], length_floor);
  return c;
}

ParkingLotPlanner::ParkingLotPlanner(const LotPlanner& planner, PlannerOptions options)
    : planner_(planner), options_(options) {}

const std::vector<std::string>& ParkingLotPlanner::FeatureNames() const { return parking::FeatureNames(); }

Result<PlannedBehaviour> ParkingLotPlanner::PlanAll(const Eigen::VectorXd& c, double loss_weight) const {
  const int goals = static_cast<int>(planner_.lot().goals.size());
  if (loss_weight > 0 && static_cast<int>(losses_.size()) != goals)
    return Error{"loss-augmented planning needs the lot's demonstrations (one per goal)"};
  PlannedBehaviour b;
  b.cost = c;
  b.mu = Eigen::VectorXd::Zero(kNumFeatures);
  for (int g = 0; g < goals; ++g) {
    PlannerOptions opt = options_;
    opt.goal = g;
    if (loss_weight > 0) {
      opt.loss = &losses_[static_cast<size_t>(g)];
      opt.loss_weight = loss_weight;
    }
    Result<PlanResult> plan = planner_.Plan(c, opt);
    if (!plan) return plan.error();
    if (plan->status != PlanStatus::kOk) return Error{plan->message};
    if (loss_weight > 0) {
      // neither search is exact: the plain plan is a candidate too, and the loss-augmented answer
      // is the better of the two under c − ℓ·loss (so it never loses to the plain plan)
      PlannerOptions plain_opt = opt;
      plain_opt.loss = nullptr;
      plain_opt.loss_weight = 0.0;
      Result<PlanResult> plain = planner_.Plan(c, plain_opt);
      if (!plain) return plain.error();
      if (plain->status == PlanStatus::kOk) {
        plain->loss = losses_[static_cast<size_t>(g)].Compute(plain->path);
        plain->cost -= loss_weight * plain->loss;
        if (plain->cost < plan->cost) plan = std::move(plain);
      }
    }
    b.mu += plan->features;
    b.loss += plan->loss;
    b.plans.push_back(std::move(*plan));
  }
  b.mu /= static_cast<double>(b.plans.size());
  b.loss /= static_cast<double>(b.plans.size());
  return b;
}

Result<int> ParkingLotPlanner::Add(const Eigen::VectorXd& c, double loss_weight) const {
  Result<PlannedBehaviour> b = PlanAll(c, loss_weight);
  if (!b) return b.error();
  behaviours_.push_back(std::move(*b));
  return static_cast<int>(behaviours_.size()) - 1;
}

Status ParkingLotPlanner::SetDemonstrations(const std::vector<Demonstration>& demos, double band) {
  if (!(band > 0)) return Error{"the demonstration band must be > 0 m"};
  std::vector<DemonstrationLoss> losses;
  for (int g = 0; g < static_cast<int>(planner_.lot().goals.size()); ++g) {
    const Demonstration* found = nullptr;
    for (const Demonstration& d : demos)
      if (d.goal == g) {
        found = &d;
        break;
      }
    if (!found)
      return Error{"goal " + std::to_string(g) + " of \"" + planner_.lot().name + "\" has no demonstration"};
    losses.emplace_back(planner_.features(), planner_.checker().field(), found->ToPath(), band);
  }
  losses_ = std::move(losses);
  return Status::Ok();
}

Result<learners::BestResponse> ParkingLotPlanner::Solve(const Eigen::VectorXd& w, std::stop_token stop) {
  if (stop.stop_requested()) return Error{"planning cancelled"};
  if (w.size() != kNumFeatures) return Error{"reward weights of the wrong size for the parking lot"};
  const auto started = std::chrono::steady_clock::now();
  Result<int> index = Add(CostFromReward(w));
  if (!index) return index.error();
  const PlannedBehaviour& b = behaviours_[static_cast<size_t>(*index)];
  learners::BestResponse out;
  out.policy = std::make_shared<const engine::Policy>(engine::Policy::Deterministic({*index}, *index + 1));
  out.mu = b.mu;
  out.value = w.dot(b.mu);
  for (const PlanResult& p : b.plans) out.stats.sweeps += p.iterations;
  out.stats.converged = true;
  out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return out;
}

Result<learners::BestResponse> ParkingLotPlanner::SolveLossAugmented(const Eigen::VectorXd& w,
                                                                     const Eigen::VectorXd& state_loss,
                                                                     std::stop_token stop) {
  if (stop.stop_requested()) return Error{"planning cancelled"};
  if (w.size() != kNumFeatures) return Error{"reward weights of the wrong size for the parking lot"};
  if (state_loss.size() > 1 || (state_loss.size() == 1 && !(state_loss[0] >= 0 && std::isfinite(state_loss[0]))))
    return Error{"the parking lot's loss is one value >= 0, the loss per normalised metre off the demonstration"};
  if (losses_.empty())
    return Error{"Maximum Margin Planning in \"" + planner_.lot().name +
                 "\" needs its demonstrations for the loss (ParkingLotPlanner::SetDemonstrations)"};
  const double l = state_loss.size() == 1 ? state_loss[0] : 1.0;
  const auto started = std::chrono::steady_clock::now();
  Eigen::VectorXd c = CostFromReward(w);
  c[kLength] = std::max(c[kLength], l + 1e-3);
  Result<int> index = l > 0 ? Add(c, l) : Add(c);
  if (!index) return index.error();
  const PlannedBehaviour& b = behaviours_[static_cast<size_t>(*index)];
  learners::BestResponse out;
  out.policy = std::make_shared<const engine::Policy>(engine::Policy::Deterministic({*index}, *index + 1));
  out.mu = b.mu;
  out.loss = l * b.loss;
  out.value = w.dot(b.mu) + out.loss;
  for (const PlanResult& p : b.plans) out.stats.sweeps += p.iterations;
  out.stats.converged = true;
  out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return out;
}

Result<learners::LossAugmentation> ParkingLotPlanner::MmpLoss(const std::vector<engine::Trajectory>* demonstrations,
                                                               double loss_weight) const {
  (void)demonstrations;  // the loss is path-level, against the lot's own demonstrations
  if (!(loss_weight >= 0 && std::isfinite(loss_weight)))
    return Error{"the parking lot's loss is one value >= 0, the loss per normalised metre off the demonstration"};
  if (losses_.empty())
    return Error{"Maximum Margin Planning in \"" + planner_.lot().name +
                 "\" needs its demonstrations for the loss (ParkingLotPlanner::SetDemonstrations)"};
  learners::LossAugmentation out;
  out.loss = Eigen::VectorXd::Constant(1, loss_weight);
  out.projection = MmpFeasibleRewards(loss_weight);
  return out;
}

Result<Eigen::VectorXd> ParkingLotPlanner::Evaluate(const engine::Policy& policy) {
  if (policy.num_states() != 1 || !policy.IsDeterministic() || policy.Action(0) < 0 ||
      policy.Action(0) >= static_cast<int>(behaviours_.size()))
    return Error{last_error_.empty() ? "not a behaviour of this parking-lot planner" : last_error_};
  return behaviours_[static_cast<size_t>(policy.Action(0))].mu;
}

engine::Policy ParkingLotPlanner::RandomBehaviour(uint64_t seed) const {
  engine::Rng rng(seed);
  Eigen::VectorXd c(kNumFeatures);
  for (int k = 0; k < kNumFeatures; ++k) c[k] = rng.Uniform();
  c[kLength] = std::max(c[kLength], 0.1);
  Result<int> index = Add(c);
  if (!index) {
    last_error_ = "the random initial behaviour could not be planned: " + index.error().message;
    return engine::Policy::Deterministic({0}, 1);  // Evaluate reports the failure
  }
  return engine::Policy::Deterministic({*index}, *index + 1);
}

}  // namespace apprentice::tasks::parking

#include "engine/learners/abbeel_ng.h"
#include "engine/learners/mmp.h"

namespace apprentice::tasks::parking {

namespace {
// Each test lot planned under the learned cost and under the style's hidden cost (what the
// demonstrator would have done there), for the report's side-by-side table.
void PlanTestLots(const std::vector<const LotPlanner*>& tests, const std::string& style,
                  const StyleExperimentOptions& options, StyleReport& report) {
  for (const LotPlanner* test : tests) {
    ParkingLotPlanner tp(*test, options.test_planner);
    TestLotPlan t;
    t.lot = test->lot().name;
    t.learned = tp.PlanAll(report.cost);
    t.expert = tp.PlanAll(StyleCost(style));
    report.tests.push_back(std::move(t));
  }
}
}  // namespace

Result<StyleReport> LearnStyle(const LotPlanner& training, const std::string& style,
                               const std::vector<Demonstration>& demos,
                               const std::vector<const LotPlanner*>& tests,
                               const StyleExperimentOptions& options) {
  if (demos.empty()) return Error{style + ": no demonstrations"};
  const auto started = std::chrono::steady_clock::now();
  StyleReport report;
  report.style = style;
  report.mu_demo = DemonstrationFeatures(training.features(), demos);
  ParkingLotPlanner planner(training, options.learn_planner);
  learners::AbbeelNgOptions ang;
  ang.method = learners::AbbeelNgMethod::kProjection;
  ang.epsilon = options.epsilon;
  ang.max_iterations = options.learner_iterations;
  ang.seed = options.seed;
  auto learner = learners::AbbeelNgLearner::Create(planner, report.mu_demo, ang);
  if (!learner) return learner.error();
  std::stop_source never;
  if (Status st = learners::RunToCompletion(**learner, never.get_token()); !st)
    return Error{style + ": learning failed: " + st.error().message};
  const learners::LearnedResult learned = (*learner)->Learned();
  report.iterations = static_cast<int>((*learner)->History().size()) - 1;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (learned.closest_single < 0) return Error{style + ": the learner found no behaviour"};
  const auto& policy = learned.policies[static_cast<size_t>(learned.closest_single)];
  const PlannedBehaviour& best = planner.Behaviours()[static_cast<size_t>(policy->Action(0))];
  report.cost = best.cost;
  report.mu_learned = best.mu;
  report.distance = (report.mu_demo - best.mu).norm();
  report.mix_distance = (report.mu_demo - learned.mu_mix).norm();
  // the reward weights of that behaviour: the record of the iteration that planned it
  report.weights = learned.weights;
  for (const auto& rec : (*learner)->History())
    if (rec->mu.size() && (rec->mu - best.mu).norm() == 0.0 && rec->weights.size()) report.weights = rec->weights;
  PlanTestLots(tests, style, options, report);
  return report;
}

std::function<Eigen::VectorXd(const Eigen::VectorXd&)> MmpFeasibleRewards(double loss) {
  // the feasible rewards: every feature is a cost (w ≤ 0), and a metre costs more than the loss
  // can pay back (w_length ≤ −ℓ − 10⁻³), so the loss-augmented plan is the exact best response
  const double length_cap = -loss - 1e-3;
  return [length_cap](const Eigen::VectorXd& w) {
    Eigen::VectorXd p = w.cwiseMin(0.0);
    p[kLength] = std::min(p[kLength], length_cap);
    return p;
  };
}

learners::MmpOptions ParkingMmpOptions(double rate, double regularization, int iterations, double loss) {
  learners::MmpOptions mo;
  mo.rate = rate;
  mo.regularization = regularization;
  mo.max_iterations = iterations;
  mo.projection = MmpFeasibleRewards(loss);
  return mo;
}

learners::Capabilities ParkingCapabilities() {
  learners::Capabilities c;
  c.has_mdp = false;
  c.loss_augmented = true;
  c.features_more_is_better = false;
  c.has_environment = true;  // ParkingTask::MakeEnvironment / MakeExpert (environment.h)
  return c;
}

learners::LearnerRegistry ParkingLearners() {
  learners::LearnerRegistry r = learners::DefaultRegistry();
  (void)r.MoveToFront("projection");
  (void)r.WithDefault("mmp", "rate", StyleExperimentOptions{}.mmp_rate);  // the style experiment's α_t = 1/√t
  (void)r.Adjust("mmp", [](learners::LearnerInfo& m) {
    m.description =
        "Subgradient descent on the structured hinge: plan with a loss for driving off the demonstrated path, step w towards μ_E.";
    learners::ParamSpec loss;
    loss.name = "loss";
    loss.label = "loss ℓ";
    loss.kind = learners::ParamKind::kDouble;
    loss.default_value = StyleExperimentOptions{}.mmp_loss;
    loss.min = 0.0;
    loss.max = 10.0;
    loss.tooltip = "Loss per normalised metre driven farther than 1.5 m from the demonstration of that goal.";
    m.params.push_back(loss);
    // the path-level loss above is this task's only margin (the tabular margins need cells)
    std::erase_if(m.params, [](const learners::ParamSpec& p) { return p.name == "margin"; });
  });
  return r;
}

std::vector<learners::LearnerInfo> ParkingOfferedLearners() { return ParkingLearners().Offered(ParkingCapabilities()); }

Result<StyleReport> LearnStyleMmp(const std::vector<TrainingLot>& training, const std::string& style,
                                  const std::vector<const LotPlanner*>& tests,
                                  const StyleExperimentOptions& options) {
  if (training.empty()) return Error{style + ": MMP needs at least one training lot"};
  const auto started = std::chrono::steady_clock::now();
  std::vector<std::unique_ptr<ParkingLotPlanner>> planners;
  std::vector<learners::MmpWorld> worlds;
  StyleReport report;
  report.style = style;
  for (const TrainingLot& t : training) {
    if (!t.planner || t.demos.empty()) return Error{style + ": a training lot without a planner or demonstrations"};
    planners.push_back(std::make_unique<ParkingLotPlanner>(*t.planner, options.learn_planner));
    if (Status st = planners.back()->SetDemonstrations(t.demos, options.mmp_band); !st)
      return Error{style + ": " + st.error().message};
    learners::MmpWorld world;
    world.planner = planners.back().get();
    world.mu_expert = DemonstrationFeatures(t.planner->features(), t.demos);
    Result<learners::LossAugmentation> loss = planners.back()->MmpLoss(nullptr, options.mmp_loss);
    if (!loss) return Error{style + ": " + loss.error().message};
    world.state_loss = loss->loss;  // {ℓ}
    worlds.push_back(world);
  }
  report.mu_demo = worlds[0].mu_expert;
  learners::MmpOptions mo =
      ParkingMmpOptions(options.mmp_rate, options.mmp_regularization, options.learner_iterations, options.mmp_loss);
  mo.per_feature_steps = options.mmp_per_feature_steps;
  auto learner = learners::MmpLearner::Create(worlds, mo);
  if (!learner) return Error{style + ": " + learner.error().message};
  std::stop_source never;
  if (Status st = learners::RunToCompletion(**learner, never.get_token()); !st)
    return Error{style + ": learning failed: " + st.error().message};
  const learners::LearnedResult learned = (*learner)->Learned();
  report.iterations = static_cast<int>((*learner)->History().size());
  report.weights = learned.weights;
  report.cost = CostFromReward(learned.weights);
  Result<PlannedBehaviour> plain = planners[0]->PlanAll(report.cost);
  if (!plain) return Error{style + ": " + plain.error().message};
  report.mu_learned = plain->mu;
  report.distance = (report.mu_demo - plain->mu).norm();
  report.mix_distance = report.distance;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  PlanTestLots(tests, style, options, report);
  return report;
}

}  // namespace apprentice::tasks::parking
