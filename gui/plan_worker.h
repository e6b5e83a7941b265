#pragma once
// Re-plans with value iteration off the UI thread whenever the what-if weights or the world
// change (STYLE.md §4 in miniature): requests in, immutable snapshots out. A newer request
// cancels the one being solved. The UI never waits on it, except `WaitFor` in scripts and tests.

#include <Eigen/Core>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>

#include "engine/mdp.h"
#include "engine/policy.h"

namespace apprentice::gui {

/// The plan for one request. Immutable once published; safe to read from any thread.
struct PlanSnapshot {
  uint64_t request = 0;          ///< the id Request returned
  Eigen::VectorXd weights;       ///< w the plan is for
  Eigen::VectorXd rewards;       ///< r(s) = w·φ(s)
  Eigen::VectorXd values;        ///< V*(s)
  engine::Policy greedy;         ///< a greedy policy under V*
  int sweeps = 0;
  bool converged = false;
  double millis = 0.0;           ///< solve time
  std::string status;            ///< "ok", or what went wrong
};

/// One worker thread. Request/Latest/WaitFor may be called from any thread; the destructor
/// cancels the current solve and joins (it returns within one value-iteration sweep).
class PlanWorker {
 public:
  PlanWorker();
  ~PlanWorker();
  PlanWorker(const PlanWorker&) = delete;
  PlanWorker& operator=(const PlanWorker&) = delete;

  /// Asks for a plan of `mdp` under `weights` (which must have mdp->num_features() entries);
  /// supersedes and cancels any earlier request. Returns the request id.
  uint64_t Request(std::shared_ptr<const engine::TabularMdp> mdp, Eigen::VectorXd weights);
  /// The newest published plan (null before the first one).
  std::shared_ptr<const PlanSnapshot> Latest() const;
  /// Blocks until the plan for request `id` (or a newer one) is published, or the timeout passes.
  bool WaitFor(uint64_t id, std::chrono::milliseconds timeout) const;
  /// True while a request is waiting or being solved.
  bool Busy() const;

 private:
  struct Job {
    uint64_t id = 0;
    std::shared_ptr<const engine::TabularMdp> mdp;
    Eigen::VectorXd weights;
  };
  void Loop(std::stop_token stop);

  mutable std::mutex mutex_;  // guards everything below except thread_
  mutable std::condition_variable_any changed_;
  std::optional<Job> pending_;
  std::stop_source running_;  // cancels the solve in progress
  bool solving_ = false;
  uint64_t next_id_ = 1;
  std::shared_ptr<const PlanSnapshot> latest_;
  std::jthread thread_;  // last: started after the members above exist
};

}  // namespace apprentice::gui
