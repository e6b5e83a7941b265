#pragma once
// The workbench's Fleet mode (docs/fleet.md, "The workbench"), without ImGui: a FleetRunner over
// the active task's environment (through the Task interface only: no task or learner is named
// here), the person at the keyboard as a FleetPerson (a click or a number key picks a robot, the
// task's keys drive it, Space hands back) and the concentration game they play by mouse while no
// robot needs them. gui/views/fleet_view.cpp draws it.
//
// Stepping: on a FleetWorker (engine/imitation/fleet_worker.h), live at the fleet's rate by the
// wall clock, or by exact ticks from scripts (headless screenshots repeat: a script waits for its
// ticks). The UI draws the worker's newest snapshot and never waits on a tick or a refit.
//
// Thread contract: FleetMode is the UI thread's. KeyboardFleetPerson is fed by the UI thread and
// asked by the worker; a mutex guards its state.

#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "engine/imitation/fleet.h"
#include "engine/imitation/fleet_worker.h"
#include "engine/imitation/memory_game.h"
#include "engine/input.h"
#include "engine/result.h"

namespace apprentice::tasks {
class Task;
}

namespace apprentice::gui {

/// The person at the keyboard, for the fleet runner.
class KeyboardFleetPerson final : public imitation::FleetPerson {
 public:
  KeyboardFleetPerson(const imitation::HumanControl* human, uint64_t seed) : human_(human), game_(8, seed) {}
  /// Robot `robot` picked (click, number key), −1 hands back (Space).
  void Pick(int robot) {
    std::lock_guard lock(mutex_);
    wanted_ = robot;
  }
  /// The keys this frame (kept until the next tick, so a press between ticks is not lost).
  void Feed(const engine::KeyInput& keys);
  /// A card clicked in the side panel (refused while the person drives a robot).
  imitation::MemoryGame::Flip Turn(int card);
  /// A copy of the board, and whether the person drives a robot (the UI's view of them).
  imitation::MemoryGame Game() const {
    std::lock_guard lock(mutex_);
    return game_;
  }
  bool driving() const {
    std::lock_guard lock(mutex_);
    return driving_;
  }

  int Control(const imitation::FleetView& view) override;
  std::optional<imitation::Action> Act(int robot, const imitation::Environment& env) override;
  int SidePairs() const override {
    std::lock_guard lock(mutex_);
    return game_.pairs_found();
  }
  int SideMoves() const override {
    std::lock_guard lock(mutex_);
    return game_.moves();
  }

 private:
  mutable std::mutex mutex_;  // guards everything below but human_
  const imitation::HumanControl* human_;
  imitation::MemoryGame game_;
  engine::KeyInput keys_;
  int wanted_ = -1;
  bool driving_ = false;
};

class FleetMode {
 public:
  /// Starts a session on `task`'s current document (its environment, expert and keys).
  Status Start(tasks::Task& task, imitation::FleetCondition condition, int robots, uint64_t seed, bool run_live);
  void Stop();
  bool active() const { return static_cast<bool>(worker_); }
  /// Exactly `ticks` ticks on the worker, waiting for them (scripts).
  Status Ticks(int ticks);
  /// The worker's newest snapshot (active sessions only); its error, if a tick failed.
  std::shared_ptr<const imitation::FleetSnapshot> snapshot() const { return worker_->Latest(); }
  KeyboardFleetPerson* person() const { return person_.get(); }
  tasks::Task* task() const { return task_; }
  /// Live (paced by the wall clock) or stepped by scripts.
  bool live() const { return live_; }
  const std::string& error() const { return error_; }
  /// A live tick's failure, once (the frame reports it). Also keeps a session that just ended
  /// for the comparison page. Called once a frame.
  std::string NewError();

  /// The comparison page (fleet_comparison_view.cpp): a session of each condition, the last one
  /// run here (kept when it ends or is stopped) or one loaded from its session file.
  const imitation::FleetMetrics* compared(imitation::FleetCondition c) const;
  /// Loads a session file (`apprentice fleet` writes them) into its condition's slot.
  Status LoadCompared(const std::string& path);
  void ShowComparison(bool on) { comparison_ = on; }
  bool showing_comparison() const { return comparison_; }

 private:
  tasks::Task* task_ = nullptr;
  std::unique_ptr<KeyboardFleetPerson> person_;
  std::unique_ptr<imitation::FleetWorker> worker_;  // after person_: joined first
  bool live_ = false;
  std::string error_;
  bool error_reported_ = false;
  bool kept_ = false;  // this session's metrics are in compared_
  void Keep();
  std::optional<imitation::FleetMetrics> compared_[2];  // robot-gated, human-gated
  bool comparison_ = false;
};

}  // namespace apprentice::gui
