#pragma once
// Re-plans with value iteration off the UI thread whenever the what-if weights or the world
// change, on an engine::LatestWorker (engine/worker.h): requests in, immutable snapshots out. A
// newer request cancels the one being solved. The UI never waits on it, except `WaitFor` in
// scripts and tests.

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "engine/mdp.h"
#include "engine/policy.h"
#include "engine/worker.h"

namespace apprentice::tasks::gridworld {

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

/// The gridworld's what-if planning on an engine::LatestWorker (one thread, the newest request
/// wins). Request/Latest/WaitFor may be called from any thread; the destructor cancels the current
/// solve and joins (it returns within one value-iteration sweep).
class PlanWorker {
 public:
  /// Asks for a plan of `mdp` under `weights` (which must have mdp->num_features() entries);
  /// supersedes and cancels any earlier request. Returns the request id.
  uint64_t Request(std::shared_ptr<const engine::TabularMdp> mdp, Eigen::VectorXd weights);
  /// The newest published plan (null before the first one).
  std::shared_ptr<const PlanSnapshot> Latest() const { return worker_.Latest(); }
  /// Blocks until the plan for request `id` (or a newer one) is published, or the timeout passes.
  bool WaitFor(uint64_t id, std::chrono::milliseconds timeout) const {
    return worker_.WaitFor(id, timeout) && worker_.LatestId() >= id;
  }
  /// True while a request is waiting or being solved.
  bool Busy() const { return worker_.Busy(); }

 private:
  engine::LatestWorker<PlanSnapshot> worker_;
};

}  // namespace apprentice::tasks::gridworld
