#pragma once
// Background work off the UI thread, one job at a time, the newest request winning (STYLE.md §4:
// requests in, immutable snapshots out). A request supersedes the waiting one and cancels the one
// being worked on through its stop_token; a job that sees the stop returns null and publishes
// nothing. The workbench has two kinds of background work and no more: the learners, each on its
// LearnerRunner thread (engine/learners/learner_runner.h), and a task's planning on one of these
// (the gridworld's what-if plan, the parking lot's plan under the learned cost, the terrain's
// crossings), so the UI thread never plans.
//
// Thread contract: every member may be called from any thread; results are immutable and shared.
// The destructor cancels the job in progress and joins (jobs must honour their stop_token).

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <thread>
#include <utility>

namespace apprentice::engine {

template <typename R>
class LatestWorker {
 public:
  /// The work of one request, given its id; returns null when it was cancelled (nothing is
  /// published then).
  using Job = std::function<std::shared_ptr<const R>(uint64_t id, std::stop_token)>;

  LatestWorker() : thread_([this](std::stop_token stop) { Loop(stop); }) {}
  ~LatestWorker() {
    {
      std::lock_guard lock(mutex_);
      running_.request_stop();
    }
    thread_.request_stop();
    changed_.notify_all();
  }
  LatestWorker(const LatestWorker&) = delete;
  LatestWorker& operator=(const LatestWorker&) = delete;

  /// Queues `job`, superseding the waiting one and cancelling the running one; returns its id
  /// (ids increase from 1).
  uint64_t Request(Job job) {
    uint64_t id;
    {
      std::lock_guard lock(mutex_);
      id = next_id_++;
      pending_.emplace(id, std::move(job));
      running_.request_stop();
    }
    changed_.notify_all();
    return id;
  }
  /// The newest published result (null before the first) and the id of its request (0: none).
  std::shared_ptr<const R> Latest() const {
    std::lock_guard lock(mutex_);
    return latest_;
  }
  uint64_t LatestId() const {
    std::lock_guard lock(mutex_);
    return latest_id_;
  }
  /// Blocks until the result of request `id` (or of a newer one) is published, or the timeout
  /// passes (scripts and tests only: the UI never waits).
  template <typename Rep, typename Period>
  bool WaitFor(uint64_t id, std::chrono::duration<Rep, Period> timeout) const {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return latest_id_ >= id || (!busy_ && !pending_ && last_done_ >= id); });
  }
  /// True while a request waits or runs.
  bool Busy() const {
    std::lock_guard lock(mutex_);
    return busy_ || pending_.has_value();
  }

 private:
  void Loop(std::stop_token stop) {
    // background work: let the UI (and the rasteriser's threads) win when cores are scarce; on
    // Linux a thread's nice value is its own
    setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10);
    while (true) {
      std::pair<uint64_t, Job> job;
      std::stop_token cancel;
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, stop, [&] { return pending_.has_value(); });
        if (stop.stop_requested()) return;
        job = std::move(*pending_);
        pending_.reset();
        running_ = std::stop_source();
        cancel = running_.get_token();
        busy_ = true;
      }
      std::shared_ptr<const R> result = job.second(job.first, cancel);
      {
        std::lock_guard lock(mutex_);
        busy_ = false;
        last_done_ = job.first;
        if (result && !cancel.stop_requested()) latest_ = std::move(result), latest_id_ = job.first;
      }
      changed_.notify_all();
      if (stop.stop_requested()) return;
    }
  }

  mutable std::mutex mutex_;  // guards everything below except thread_
  mutable std::condition_variable_any changed_;
  std::optional<std::pair<uint64_t, Job>> pending_;
  std::stop_source running_;  // cancels the job in progress
  bool busy_ = false;
  uint64_t next_id_ = 1;
  uint64_t last_done_ = 0;  // the newest request that ran (published or cancelled)
  uint64_t latest_id_ = 0;
  std::shared_ptr<const R> latest_;
  std::jthread thread_;  // last: started after the members above exist
};

}  // namespace apprentice::engine
