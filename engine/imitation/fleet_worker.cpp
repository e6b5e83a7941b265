// The fleet runner on its own thread (fleet_worker.h).

#include "engine/imitation/fleet_worker.h"

#include <algorithm>

namespace apprentice::imitation {

FleetWorker::FleetWorker(std::unique_ptr<FleetRunner> runner)
    : runner_(std::move(runner)), options_(runner_->options()), latest_(Snap("")),
      thread_([this](std::stop_token stop) { Loop(stop); }) {}

FleetWorker::~FleetWorker() {
  thread_.request_stop();
  changed_.notify_all();
}

void FleetWorker::Live(bool on) {
  {
    std::lock_guard lock(mutex_);
    live_ = on;
  }
  changed_.notify_all();
}

void FleetWorker::RunTicks(int ticks) {
  {
    std::lock_guard lock(mutex_);
    owed_ += std::max(ticks, 0);
  }
  changed_.notify_all();
}

bool FleetWorker::WaitIdle(std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return owed_ == 0 || failed_ || latest_->done; });
}

std::shared_ptr<const FleetSnapshot> FleetWorker::Latest() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

std::shared_ptr<const FleetSnapshot> FleetWorker::Snap(const std::string& error) const {
  auto s = std::make_shared<FleetSnapshot>();
  s->view = runner_->View();
  s->metrics = runner_->Metrics();
  s->robots.resize(static_cast<size_t>(options_.robots));
  for (int i = 0; i < options_.robots; ++i) runner_->environment(i).Draw(&s->robots[static_cast<size_t>(i)]);
  s->total_ticks = runner_->total_ticks();
  s->done = runner_->Done();
  s->digest = runner_->Digest();
  s->error = error;
  return s;
}

void FleetWorker::Loop(std::stop_token stop) {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / options_.steps_per_second));
  Clock::time_point next_due = Clock::now();
  bool was_live = false;
  while (!stop.stop_requested()) {
    bool owed = false;  // a requested tick (else a live one, due by the clock)
    {
      std::unique_lock lock(mutex_);
      const auto ready = [&] { return !failed_ && !latest_->done && (owed_ > 0 || live_); };
      changed_.wait(lock, stop, ready);
      if (stop.stop_requested()) return;
      if (owed_ > 0) {
        // counted off only once its snapshot is published: WaitIdle must not return mid-tick
        owed = true;
      } else {
        // live: at the fleet's rate by the wall clock, catching up at most 5 ticks
        const Clock::time_point now = Clock::now();
        if (!was_live) next_due = now;
        was_live = true;
        next_due = std::max(next_due, now - 5 * period);
        if (now >= next_due) {
          next_due += period;
        } else {
          changed_.wait_until(lock, stop, next_due, [&] { return owed_ > 0 || !live_; });
          if (!live_) was_live = false;
          continue;
        }
      }
    }
    const Status s = runner_->Tick();
    std::shared_ptr<const FleetSnapshot> snap = Snap(s ? "" : s.error().message);
    {
      std::lock_guard lock(mutex_);
      latest_ = std::move(snap);
      if (owed && owed_ > 0) --owed_;
      if (!s) failed_ = true, owed_ = 0;
      if (latest_->done) owed_ = 0;
    }
    changed_.notify_all();
  }
}

}  // namespace apprentice::imitation
