#include "gui/plan_worker.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "engine/solvers.h"

namespace apprentice::gui {

PlanWorker::PlanWorker() : thread_([this](std::stop_token stop) { Loop(stop); }) {}

PlanWorker::~PlanWorker() {
  {
    std::lock_guard lock(mutex_);
    running_.request_stop();
  }
  thread_.request_stop();
  changed_.notify_all();
  // jthread joins here
}

uint64_t PlanWorker::Request(std::shared_ptr<const engine::TabularMdp> mdp, Eigen::VectorXd weights) {
  uint64_t id;
  {
    std::lock_guard lock(mutex_);
    id = next_id_++;
    pending_ = Job{id, std::move(mdp), std::move(weights)};
    running_.request_stop();
  }
  changed_.notify_all();
  return id;
}

std::shared_ptr<const PlanSnapshot> PlanWorker::Latest() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

bool PlanWorker::WaitFor(uint64_t id, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return latest_ && latest_->request >= id; });
}

bool PlanWorker::Busy() const {
  std::lock_guard lock(mutex_);
  return solving_ || pending_.has_value();
}

void PlanWorker::Loop(std::stop_token stop) {
  // background work: let the UI (and the rasteriser's threads) win when cores are scarce
  setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10);
  while (true) {
    Job job;
    std::stop_token cancel;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, stop, [&] { return pending_.has_value(); });
      if (stop.stop_requested()) return;
      job = std::move(*pending_);
      pending_.reset();
      running_ = std::stop_source();
      cancel = running_.get_token();
      solving_ = true;
    }
    auto snapshot = std::make_shared<PlanSnapshot>();
    snapshot->request = job.id;
    snapshot->weights = job.weights;
    const auto t0 = std::chrono::steady_clock::now();
    bool cancelled = false;
    if (!job.mdp || job.weights.size() != job.mdp->num_features()) {
      snapshot->status = "the weights do not match the features";
    } else {
      const engine::Reward reward = engine::LinearReward(*job.mdp, job.weights);
      snapshot->rewards = reward.state;
      engine::ValueIterationOptions options;
      options.tolerance = 1e-6;
      options.stop = cancel;
      engine::ValueIterationResult vi = engine::SolveValueIteration(*job.mdp, reward, options);
      cancelled = vi.cancelled;
      snapshot->values = std::move(vi.values);
      snapshot->greedy = std::move(vi.greedy);
      snapshot->sweeps = vi.sweeps;
      snapshot->converged = vi.converged;
      snapshot->status = vi.converged ? "ok" : "not converged";
    }
    snapshot->millis = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    {
      std::lock_guard lock(mutex_);
      solving_ = false;
      if (!cancelled) latest_ = std::move(snapshot);  // a cancelled solve is superseded: drop it
    }
    changed_.notify_all();
    if (stop.stop_requested()) return;
  }
}

}  // namespace apprentice::gui
