#include "engine/learners/learner_runner.h"

#include <cstdio>
#include <exception>
#include <utility>

namespace apprentice::learners {

const char* RunnerStateName(RunnerState state) {
  switch (state) {
    case RunnerState::kIdle: return "idle";
    case RunnerState::kRunning: return "running";
    case RunnerState::kPaused: return "paused";
    case RunnerState::kFinished: return "finished";
    case RunnerState::kFailed: return "failed";
    case RunnerState::kStopped: return "stopped";
  }
  return "?";
}

LearnerRunner::LearnerRunner() : latest_(std::make_shared<LearnerSnapshot>()) {}

LearnerRunner::~LearnerRunner() { Stop(); }

void LearnerRunner::Start(std::unique_ptr<Learner> learner, bool paused) {
  Stop();
  {
    std::lock_guard lock(control_mutex_);
    commands_.clear();
    paused_ = paused;
    steps_requested_ = 0;
  }
  learner_ = std::move(learner);
  {
    // a fresh snapshot for the new learner; versions keep increasing across runs
    std::lock_guard lock(snapshot_mutex_);
    auto fresh = std::make_shared<LearnerSnapshot>();
    fresh->state = paused ? RunnerState::kPaused : RunnerState::kRunning;
    fresh->learner = learner_->Name();
    fresh->status = paused ? "paused before the first iteration" : "starting";
    fresh->version = latest_->version + 1;
    latest_ = std::move(fresh);
  }
  published_.notify_all();
  thread_ = std::jthread([this](std::stop_token stop) { Loop(stop); });
}

void LearnerRunner::Pause() {
  std::lock_guard lock(control_mutex_);
  paused_ = true;
  steps_requested_ = 0;
}

void LearnerRunner::Resume() {
  {
    std::lock_guard lock(control_mutex_);
    paused_ = false;
  }
  control_.notify_all();
}

void LearnerRunner::StepOnce() {
  {
    std::lock_guard lock(control_mutex_);
    paused_ = true;
    ++steps_requested_;
  }
  control_.notify_all();
}

void LearnerRunner::Stop() {
  if (thread_.joinable()) {
    thread_.request_stop();  // wakes the wait in Loop and cancels a running planner call
    thread_.join();
  }
  learner_.reset();
}

void LearnerRunner::Post(std::function<void(Learner&)> command) {
  {
    std::lock_guard lock(control_mutex_);
    commands_.push_back(std::move(command));
  }
  control_.notify_all();
}

std::shared_ptr<const LearnerSnapshot> LearnerRunner::Latest() const {
  std::lock_guard lock(snapshot_mutex_);
  return latest_;
}

std::shared_ptr<const LearnerSnapshot> LearnerRunner::WaitForNewer(
    int64_t version, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(snapshot_mutex_);
  published_.wait_for(lock, timeout, [&] { return latest_->version > version; });
  return latest_;
}

void LearnerRunner::Publish(RunnerState state, std::string status) {
  auto next = std::make_shared<LearnerSnapshot>();
  next->state = state;
  next->learner = learner_->Name();
  next->history = learner_->History();
  next->learned = learner_->Learned();
  next->status = std::move(status);
  {
    std::lock_guard lock(snapshot_mutex_);
    next->version = latest_->version + 1;
    latest_ = std::move(next);
  }
  published_.notify_all();
}

namespace {
std::string Describe(const IterationRecord& r) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "iteration %d: %s %.6g%s", r.iteration, r.objective_name.c_str(),
                r.objective, r.converged ? " (converged)" : "");
  return buf;
}
}  // namespace

void LearnerRunner::Loop(std::stop_token stop) {
  try {
    for (;;) {
      std::deque<std::function<void(Learner&)>> commands;
      bool step;
      {
        std::unique_lock lock(control_mutex_);
        // sleep while paused with nothing to do; a stop request wakes the wait
        control_.wait(lock, stop, [&] { return !commands_.empty() || !paused_ || steps_requested_ > 0; });
        if (stop.stop_requested()) break;
        commands.swap(commands_);
        step = !paused_ || steps_requested_ > 0;
        if (paused_ && steps_requested_ > 0) --steps_requested_;
      }
      for (auto& command : commands) command(*learner_);
      if (learner_->Done()) {
        Publish(RunnerState::kFinished, "finished after " + std::to_string(learner_->History().size()) +
                                            " iterations");
        return;
      }
      if (!step) continue;
      Result<std::shared_ptr<const IterationRecord>> record = learner_->Step(stop);
      if (!record) {
        if (stop.stop_requested()) break;
        Publish(RunnerState::kFailed, "failed: " + record.error().message);
        return;
      }
      bool paused;
      {
        std::lock_guard lock(control_mutex_);
        paused = paused_;
      }
      if (learner_->Done()) {
        Publish(RunnerState::kFinished, Describe(**record));
        return;
      }
      Publish(paused ? RunnerState::kPaused : RunnerState::kRunning, Describe(**record));
    }
    Publish(RunnerState::kStopped, "stopped after " + std::to_string(learner_->History().size()) +
                                       " iterations");
  } catch (const std::exception& e) {
    Publish(RunnerState::kFailed, std::string("failed: ") + e.what());
  }
}

}  // namespace apprentice::learners
