// The parking lot's expert (environment.h): hybrid A* plans, pure pursuit tracks.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tasks/parking_lot/environment.h"
#include "tasks/parking_lot/learning.h"

namespace apprentice::tasks::parking {

ParkingExpert::ParkingExpert(Eigen::VectorXd cost, PlannerOptions options, DriverOptions driver)
    : cost_(cost.size() ? std::move(cost) : StyleCost("nice")), options_(options), driver_(driver) {}

ParkingExpert::~ParkingExpert() = default;

Status ParkingExpert::Replan(const ParkingEnvironment& env) {
  PlannerOptions opt = options_;
  opt.goal = env.goal();
  std::string why;
  for (double margin : {kPlanMargin, 0.0}) {
    Lot lot = WithCarMargin(env.lot(), margin);
    lot.start = env.pose();
    const LotPlanner planner(lot);
    Result<PlanResult> plan = planner.Plan(cost_, opt);
    if (!plan) {
      why = plan.error().message;
      continue;
    }
    if (plan->status != PlanStatus::kOk) {
      why = plan->message;
      continue;
    }
    plan_ = std::move(plan->path);
    ++plans_;
    // the plan's runs of one direction, with their arc lengths (as DriveAlong splits its reference)
    runs_ = SplitRuns(plan_);
    run_ = idx_ = 0;
    last_plan_step_ = env.steps();
    return Status::Ok();
  }
  return Error{"the parking expert found no path to goal " + std::to_string(env.goal()) + " of \"" + env.lot().name +
               "\" from (" + std::to_string(env.pose().x) + ", " + std::to_string(env.pose().y) + "): " + why};
}

Result<imitation::Action> ParkingExpert::Act(const imitation::Environment& base) {
  const auto* env = dynamic_cast<const ParkingEnvironment*>(&base);
  if (!env) return Error{"the parking expert acts only in a parking-lot environment"};
  // a new episode (or an environment behind the one it tracked): plan again from where the car is
  const bool new_episode = env->steps() < last_step_ || env->seed() != episode_seed_ ||
                           !(env->start() == episode_start_) || runs_.empty();
  last_step_ = env->steps();
  const Pose p = env->pose();
  const Vec2 pos = p.Position();
  if (new_episode) {
    episode_seed_ = env->seed();
    episode_start_ = env->start();
    if (Status s = Replan(*env); !s) return s.error();
  } else if (env->steps() - last_plan_step_ >= kReplanInterval && run_ < runs_.size()) {
    double nearest = 1e300;
    for (const Pose& q : runs_[run_].poses) nearest = std::min(nearest, (q.Position() - pos).norm());
    if (nearest > kReplanDistance)
      if (Status s = Replan(*env); !s) return s.error();
  }
  if (runs_.empty()) return ParkingEnvironment::ToAction({0.0, 1.0, 0.0, false});  // a plan of one pose: hold

  // Pure pursuit (Coulter 1992) on the current run, the law of DriveAlong (car.cpp): steer onto the
  // arc through the look-ahead point, the speed planned to stop at the run's end.
  const DriverOptions& opt = driver_;
  const double rho = env->lot().car.min_turn_radius;
  CarControls controls;
  for (;;) {
    const DriveRun& r = runs_[run_];
    const double dir = r.reverse ? -1.0 : 1.0;
    while (idx_ + 1 < r.poses.size() &&
           (r.poses[idx_ + 1].Position() - pos).norm() <= (r.poses[idx_].Position() - pos).norm())
      ++idx_;
    const double remaining = r.s.back() - r.s[idx_];
    const double to_end = (r.poses.back().Position() - pos).norm();
    const double u = dir * env->speed();
    if ((idx_ + 1 == r.poses.size() || remaining < opt.goal_tolerance) && to_end < opt.goal_tolerance + 0.2 &&
        std::abs(u) < 0.05) {
      if (run_ + 1 == runs_.size()) {
        controls.brake = 1.0;  // parked: hold
        controls.reverse = r.reverse;
        return ParkingEnvironment::ToAction(controls);
      }
      ++run_;
      idx_ = 0;
      continue;
    }
    controls = PursueRun(r, idx_, p, u, remaining, rho, opt);
    return ParkingEnvironment::ToAction(controls);
  }
}

}  // namespace apprentice::tasks::parking
