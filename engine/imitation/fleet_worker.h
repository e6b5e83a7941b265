#pragma once
// The fleet runner on its own thread (docs/fleet.md, "The workbench"): the issue's "N environments
// stepped in lockstep at the task's rate on a worker". The worker owns a FleetRunner and ticks it
// either live, paced by the wall clock at the fleet's rate, or by an exact number of ticks asked
// for (scripts, tests: the same ticks as FleetRunner::Tick called in a loop, so a seed gives the
// same session either way). After every tick it publishes an immutable FleetSnapshot — what the
// person sees and the metrics, and every robot's environment drawn — that the UI reads without
// waiting (STYLE.md §4: requests in, snapshots out). A refit runs on the worker, never in a frame.
//
// Thread contract: every member may be called from any thread. The runner's person is called on
// the worker thread (Control, Act, AfterTick, SidePairs): a person that the UI also feeds (the
// keyboard) must guard its own state. The destructor stops the worker and joins it.

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "engine/draw_list.h"
#include "engine/imitation/fleet.h"

namespace apprentice::imitation {

/// The fleet after a tick, as the workbench draws it.
struct FleetSnapshot {
  FleetView view;
  FleetMetrics metrics;
  std::vector<engine::DrawList> robots;  ///< robot i's environment, Draw()n
  int total_ticks = 0;
  bool done = false;
  uint64_t digest = 0;                   ///< FleetRunner::Digest() after this tick
  std::string error;                     ///< a tick that failed (the worker stops ticking)
};

class FleetWorker {
 public:
  /// Starts the thread; it ticks nothing until Live(true) or RunTicks.
  explicit FleetWorker(std::unique_ptr<FleetRunner> runner);
  ~FleetWorker();
  FleetWorker(const FleetWorker&) = delete;
  FleetWorker& operator=(const FleetWorker&) = delete;

  /// Live: ticks at the fleet's rate by the wall clock (at most 5 ticks of catching up at once,
  /// as a frame used to). Off: only the ticks RunTicks asks for.
  void Live(bool on);
  /// Asks for `ticks` more ticks, as fast as they run.
  void RunTicks(int ticks);
  /// Blocks until the ticks asked for ran (or the session ended or failed), or the timeout
  /// passed; false on timeout (scripts and tests: the UI never waits).
  bool WaitIdle(std::chrono::milliseconds timeout) const;
  /// The newest snapshot (one exists from construction on).
  std::shared_ptr<const FleetSnapshot> Latest() const;
  const FleetOptions& options() const { return options_; }

 private:
  void Loop(std::stop_token stop);
  std::shared_ptr<const FleetSnapshot> Snap(const std::string& error) const;  // worker thread (or before it starts)

  std::unique_ptr<FleetRunner> runner_;  // the worker thread's after construction
  FleetOptions options_;
  mutable std::mutex mutex_;             // guards everything below but thread_
  mutable std::condition_variable_any changed_;
  int owed_ = 0;
  bool live_ = false;
  bool failed_ = false;
  std::shared_ptr<const FleetSnapshot> latest_;
  std::jthread thread_;                  // last: started after the members above exist
};

}  // namespace apprentice::imitation
