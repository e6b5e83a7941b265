#pragma once
// Runs a stepwise learner on its own thread and publishes an immutable snapshot after every
// iteration, so a UI can draw the newest one each frame without ever waiting on the learner
// (DESIGN.md "Live learning", STYLE.md §4).

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "engine/learners/learner.h"

namespace apprentice::learners {

enum class RunnerState {
  kIdle,      ///< nothing started
  kRunning,   ///< iterating
  kPaused,    ///< waiting for Resume or StepOnce
  kFinished,  ///< the learner's stopping rule held or its budget is spent
  kFailed,    ///< Step returned an error or threw; `status` says why
  kStopped,   ///< cancelled by Stop()
};

/// A short lowercase word for the state ("running", "paused", ...).
const char* RunnerStateName(RunnerState state);

/// What the UI may see of a learner. Immutable once published; share it freely across threads.
struct LearnerSnapshot {
  RunnerState state = RunnerState::kIdle;
  std::string learner;  ///< the learner's Name()
  /// Every record so far, oldest first (the records themselves are shared, never copied).
  std::vector<std::shared_ptr<const IterationRecord>> history;
  LearnedResult learned;  ///< the learner's result after the last iteration
  std::string status;     ///< one line for people: "iteration 7: margin 0.0123", "failed: ..."
  int64_t version = 0;    ///< increases with every publish
};

/// Owns the learner thread. Thread contract: every public method may be called from any thread
/// (in practice the UI thread); the learner itself is only touched on the learner thread.
class LearnerRunner {
 public:
  LearnerRunner();
  ~LearnerRunner();  ///< Stop()s any running learner
  LearnerRunner(const LearnerRunner&) = delete;
  LearnerRunner& operator=(const LearnerRunner&) = delete;

  /// Stops any current learner, then starts `learner` (running, or paused when `paused`).
  void Start(std::unique_ptr<Learner> learner, bool paused = false);
  void Pause();
  void Resume();
  /// Runs exactly one more iteration, then pauses (the classroom step mode).
  void StepOnce();
  /// Cancels: requests stop (the learner's planner polls it between and within sweeps) and
  /// joins the thread. The snapshot then says kStopped unless the learner had already ended.
  void Stop();
  /// Applied on the learner thread before its next iteration (e.g. change a parameter).
  void Post(std::function<void(Learner&)> command);

  /// The newest snapshot (never null). Never blocks on the learner: one short lock.
  std::shared_ptr<const LearnerSnapshot> Latest() const;
  /// Blocks until a snapshot newer than `version` is published or `timeout` passes; returns the
  /// newest snapshot either way (for headless scripts and tests, never for a UI frame).
  std::shared_ptr<const LearnerSnapshot> WaitForNewer(int64_t version,
                                                      std::chrono::milliseconds timeout) const;

 private:
  void Loop(std::stop_token stop);
  void Publish(RunnerState state, std::string status);

  std::unique_ptr<Learner> learner_;  // learner thread only, while the thread runs

  mutable std::mutex snapshot_mutex_;  // guards latest_
  mutable std::condition_variable published_;
  std::shared_ptr<const LearnerSnapshot> latest_;

  std::mutex control_mutex_;  // guards the four below
  std::condition_variable_any control_;
  std::deque<std::function<void(Learner&)>> commands_;
  bool paused_ = false;
  int steps_requested_ = 0;

  std::jthread thread_;
};

}  // namespace apprentice::learners
