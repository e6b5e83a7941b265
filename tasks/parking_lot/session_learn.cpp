// The parking-lot task's learning: the learners it offers, the runs it builds over
// ParkingLotPlanner, and the learned cost planned in the open lot on a background thread (session.h).

#include "tasks/parking_lot/session.h"
#include "tasks/imitation_run.h"

#include "tasks/parking_lot/session_internal.h"

namespace apprentice::tasks::parking {

using namespace detail;

// ---- learning ----

std::vector<learners::LearnerInfo> ParkingTask::Learners() const {
  // what the parking lot offers (tasks/parking_lot/learning.h): no tabular MDP (no MaxEnt), features
  // that are all costs (no MWAL), loss-augmented planning on its path-level loss (MMP, with the
  // style experiment's defaults and its loss ℓ); projection first
  return pk::ParkingOfferedLearners();
}

std::shared_ptr<const pk::LotPlanner> ParkingTask::LotPlannerNow() {
  // the distance field and the collision checker take a moment: one per lot, kept while the lot is
  if (!lot_planner_ || lot_planner_id_ != doc_.lot_id) {
    auto planner = std::make_shared<const pk::LotPlanner>(doc_.lot);
    // GoalDistance is the planner's only lazily filled cache: filling it here leaves nothing for
    // two runs on this lot (Compare beside the current run) to race on, and hybrid A* sets no
    // process-wide state, so concurrent Plan calls are then safe
    for (int g = 0; g < static_cast<int>(doc_.lot.goals.size()); ++g) (void)planner->GoalDistance(g);
    lot_planner_ = std::move(planner);
    lot_planner_id_ = doc_.lot_id;
  }
  return lot_planner_;
}

Result<learners::BuiltRun> ParkingTask::BuildRun(const learners::LearnerInfo& info, const learners::ParamValues& params) {
  if (driving()) return Error{"finish the drive first (Enter keeps it, Escape cancels it)"};
  // behavioural cloning and the DAgger family drive the lot's Environment (tasks/imitation_run.h)
  if (info.requirements.environment) return BuildImitationRun(*this, info, params, DocumentVersion());
  if (const Status& v = Validity(); !v) return Error{"the lot is not valid: " + v.error().message};
  if (doc_.demos.empty()) return Error{"no demonstrations to learn from: drive one (Demos tab) or load a style"};
  if (Status s = learners::CheckParams(info, params); !s) return s.error();
  auto data = std::make_shared<ParkingRunData>();
  data->lot_planner = LotPlannerNow();
  // a walled-in spot fails every plan: say so now rather than from the learner thread
  for (int g = 0; g < static_cast<int>(doc_.lot.goals.size()); ++g)
    if (data->lot_planner->GoalDistance(g).Unreachable(doc_.lot.start.Position()))
      return Error{"goal " + std::to_string(g + 1) + " \"" + doc_.lot.goals[g].name +
                   "\" cannot be reached from the start: no way there keeps the car's centre half its width clear of "
                   "obstacles (the spot is walled in); move an obstacle or the goal (Edit tab)"};
  data->demos = doc_.demos;
  data->mu_demo = pk::DemonstrationFeatures(data->lot_planner->features(), data->demos);
  data->lot_name = doc_.lot.name;
  auto inner = std::make_unique<pk::ParkingLotPlanner>(*data->lot_planner, ParkingLearnOptions());
  auto get = [&](const std::string& name) {
    auto it = params.find(name);
    if (it != params.end()) return it->second;
    const learners::ParamSpec* p = info.Param(name);
    return p ? p->default_value : 0.0;
  };
  if (info.requirements.loss_augmented) {
    // Maximum Margin Planning's loss is measured against each goal's demonstration
    if (Status s = inner->SetDemonstrations(data->demos); !s)
      return Error{"Maximum Margin Planning needs a demonstration of every goal: " + s.error().message};
  }
  auto run = std::make_unique<learners::LearnerRun>();
  run->learner_id = info.id;
  run->params = params;
  run->feature_names = pk::FeatureNames();
  run->mu_expert = data->mu_demo;
  run->scaled = true;
  run->budget = static_cast<int>(get("iterations"));
  run->document_version = DocumentVersion();
  run->task_data = data;
  run->planner = std::make_unique<PublishingPlanner>(std::move(inner), data);
  // every learner through its catalog entry (MMP: the planner supplies the loss {ℓ} and the
  // feasible rewards, so the learner is LearnStyleMmp's on this one lot)
  Result<std::unique_ptr<learners::Learner>> learner = learners::BuildRegistryLearner(*run, info);
  if (!learner) return learner.error();
  learners::BuiltRun built;
  built.learner = std::move(*learner);
  last_run_ = data;
  built.run = std::move(run);
  return built;
}

// ---- the learned cost in this lot ----

Status ParkingTask::PlanLearned() {
  if (plan_worker_.Busy()) return Error{"already planning: wait for it"};
  if (!last_run_) return Error{"nothing learned yet: learn in a lot with demonstrations first (Learn tab)"};
  ParkingBehaviourPtr best = ClosestBehaviour(last_run_->Snapshot(), last_run_->mu_demo);
  if (!best) return Error{"the learning run has not planned anything yet: let it run an iteration"};
  if (const Status& v = Validity(); !v) return Error{"the lot is not valid: " + v.error().message};
  LearnedPlan job;
  job.lot_name = doc_.lot.name;
  job.document_version = doc_.lot_id;
  job.cost = best->planned.cost;
  // the style of the demonstrations it learned from (one name when they share it)
  job.style = last_run_->demos.empty() ? "demonstrated" : last_run_->demos.front().style;
  for (const pk::Demonstration& d : last_run_->demos)
    if (d.style != job.style) job.style = "mixed";
  const pk::Lot lot = doc_.lot;
  // a fresh LotPlanner on the worker thread: LotPlanner is not thread safe and a learning run may
  // still be planning with the cached one. Hybrid A* has no cancellation point: a plan runs to its
  // end (0.07–0.2 s on the shipped lots), and Busy() refuses a second one meanwhile.
  plan_request_ = plan_worker_.Request([lot, job](uint64_t, std::stop_token) mutable -> std::shared_ptr<const LearnedPlan> {
    const auto t0 = std::chrono::steady_clock::now();
    pk::LotPlanner planner(lot);
    pk::ParkingLotPlanner lp(planner, ParkingLearnOptions());  // the experiment's test_planner is the same
    job.result = lp.PlanAll(job.cost);
    job.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return std::make_shared<const LearnedPlan>(std::move(job));
  });
  Say("planning " + doc_.lot.name + " with the learned weights…");
  return Status::Ok();
}

void ParkingTask::PollPlan() {
  if (plan_worker_.LatestId() == polled_request_) return;
  polled_request_ = plan_worker_.LatestId();
  learned_plan_ = *plan_worker_.Latest();
  if (learned_plan_->result)
    Say("planned " + learned_plan_->lot_name + " with the learned weights");  // the time is in the report
  else
    Say("planning with the learned weights failed: " + learned_plan_->result.error().message, true);
}

Status ParkingTask::WaitPlan(double seconds) {
  if (plan_request_ == 0) return Error{"no plan was started (parking plan-learned)"};
  if (!plan_worker_.WaitFor(plan_request_, std::chrono::duration<double>(seconds)))
    return Error{"the plan did not finish within " + Fixed(seconds, 0) + " s"};
  PollPlan();
  if (!learned_plan_->result) return learned_plan_->result.error();
  return Status::Ok();
}

}  // namespace apprentice::tasks::parking
