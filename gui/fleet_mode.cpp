// The workbench's Fleet mode (fleet_mode.h).

#include "gui/fleet_mode.h"

#include <algorithm>
#include <chrono>

#include "tasks/imitation_run.h"
#include "tasks/task.h"

namespace apprentice::gui {

namespace im = imitation;

void KeyboardFleetPerson::Feed(const engine::KeyInput& keys) {
  std::lock_guard lock(mutex_);
  keys_.up |= keys.up, keys_.down |= keys.down, keys_.left |= keys.left, keys_.right |= keys.right;
  keys_.shift = keys.shift, keys_.ctrl = keys.ctrl;
  for (int k : keys.pressed) {
    if (k == engine::keys::kSpace) {
      wanted_ = -1;  // hand back
    } else if (k >= '1' && k <= '0' + im::kMaxFleetRobots) {
      wanted_ = k - '1';
    } else {
      keys_.pressed.push_back(k);
    }
  }
}

im::MemoryGame::Flip KeyboardFleetPerson::Turn(int card) {
  std::lock_guard lock(mutex_);
  if (driving_) return im::MemoryGame::Flip::kRefused;  // one thing at a time
  return game_.Turn(card);
}

int KeyboardFleetPerson::Control(const im::FleetView& view) {
  std::lock_guard lock(mutex_);
  // a robot the gate (or its episode's end) took back: the person is free again
  if (driving_ && view.controlled < 0 && wanted_ >= 0) wanted_ = -1;
  driving_ = false;
  if (wanted_ < 0 || wanted_ >= static_cast<int>(view.robots.size())) return -1;
  // robot-gated: only a robot that asks can be taken
  if (view.condition == im::FleetCondition::kRobotGated && view.controlled != wanted_ &&
      view.robots[static_cast<size_t>(wanted_)].mode != im::RobotMode::kWaiting) {
    wanted_ = -1;
    return -1;
  }
  driving_ = true;
  return wanted_;
}

std::optional<im::Action> KeyboardFleetPerson::Act(int, const im::Environment& env) {
  std::lock_guard lock(mutex_);
  std::optional<im::Action> a = human_ ? human_->FromKeys(keys_, env) : std::nullopt;
  keys_ = engine::KeyInput{};
  return a;
}

Status FleetMode::Start(tasks::Task& task, im::FleetCondition condition, int robots, uint64_t seed, bool run_live) {
  Stop();
  std::unique_ptr<im::Environment> env = task.MakeEnvironment();
  if (!env) return Error{"Fleet mode needs a world with an environment (a valid world with a goal)"};
  std::unique_ptr<im::Expert> expert = task.MakeExpert();
  if (!expert) return Error{"Fleet mode needs the task's expert (for the demonstrations)"};
  if (!task.Human()) return Error{"Fleet mode needs the task's keys (it has no HumanControl)"};
  person_ = std::make_unique<KeyboardFleetPerson>(task.Human(), seed);
  im::FleetOptions o;
  o.condition = condition;
  o.robots = robots;
  o.seed = seed;
  o.minutes = 10.0;
  o.policy = tasks::DefaultImitationPolicy(*env);
  o.policy.members = 5;
  o.q_steps = 200;
  Result<std::unique_ptr<im::FleetRunner>> r = im::FleetRunner::Make(*env, std::move(expert), person_.get(), o);
  if (!r) {
    person_.reset();
    return r.error();
  }
  worker_ = std::make_unique<im::FleetWorker>(std::move(*r));
  task_ = &task;
  live_ = run_live;
  error_.clear();
  error_reported_ = false;
  kept_ = false;
  worker_->Live(run_live);
  return Status::Ok();
}

void FleetMode::Stop() {
  Keep();  // a session stopped early still joins the comparison
  worker_.reset();
  person_.reset();
  task_ = nullptr;
}

void FleetMode::Keep() {
  if (!worker_ || kept_) return;
  const std::shared_ptr<const im::FleetSnapshot> snap = worker_->Latest();
  if (snap->view.tick == 0 || !snap->error.empty()) return;
  im::FleetMetrics m = snap->metrics;
  if (task_) m.task = task_->Id();
  compared_[snap->view.condition == im::FleetCondition::kRobotGated ? 0 : 1] = std::move(m);
  kept_ = true;
}

const im::FleetMetrics* FleetMode::compared(im::FleetCondition c) const {
  const std::optional<im::FleetMetrics>& m = compared_[c == im::FleetCondition::kRobotGated ? 0 : 1];
  return m ? &*m : nullptr;
}

Status FleetMode::LoadCompared(const std::string& path) {
  Result<im::FleetMetrics> m = im::LoadFleetSession(path);
  if (!m) return m.error();
  Result<im::FleetCondition> c = im::ParseCondition(m->condition);
  if (!c) return Error{path + ": " + c.error().message};
  compared_[*c == im::FleetCondition::kRobotGated ? 0 : 1] = std::move(*m);
  return Status::Ok();
}

std::string FleetMode::NewError() {
  if (worker_ && worker_->Latest()->done) Keep();
  if (!worker_ || error_reported_) return "";
  std::string e = worker_->Latest()->error;
  if (!e.empty()) error_reported_ = true, error_ = e;
  return e;
}

Status FleetMode::Ticks(int ticks) {
  if (!worker_) return Error{"no fleet session (fleet start CONDITION N)"};
  worker_->RunTicks(ticks);
  // scripts only: the UI never waits (a minute is far more than any scripted session's ticks)
  if (!worker_->WaitIdle(std::chrono::minutes(1))) return Error{"fleet: the worker did not finish its ticks in a minute"};
  if (const std::string& e = worker_->Latest()->error; !e.empty()) return error_reported_ = true, error_ = e, Error{e};
  return Status::Ok();
}

}  // namespace apprentice::gui
