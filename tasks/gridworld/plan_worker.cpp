#include "tasks/gridworld/plan_worker.h"

#include "engine/solvers.h"

namespace apprentice::tasks::gridworld {

uint64_t PlanWorker::Request(std::shared_ptr<const engine::TabularMdp> mdp, Eigen::VectorXd weights) {
  auto job = [mdp = std::move(mdp), weights = std::move(weights)](uint64_t id, std::stop_token cancel)
      -> std::shared_ptr<const PlanSnapshot> {
    auto snapshot = std::make_shared<PlanSnapshot>();
    snapshot->request = id;
    snapshot->weights = weights;
    const auto t0 = std::chrono::steady_clock::now();
    if (!mdp || weights.size() != mdp->num_features()) {
      snapshot->status = "the weights do not match the features";
    } else {
      const engine::Reward reward = engine::LinearReward(*mdp, weights);
      snapshot->rewards = reward.state;
      engine::ValueIterationOptions options;
      options.tolerance = 1e-6;
      options.stop = cancel;
      engine::ValueIterationResult vi = engine::SolveValueIteration(*mdp, reward, options);
      if (vi.cancelled) return nullptr;  // superseded: drop it
      snapshot->values = std::move(vi.values);
      snapshot->greedy = std::move(vi.greedy);
      snapshot->sweeps = vi.sweeps;
      snapshot->converged = vi.converged;
      snapshot->status = vi.converged ? "ok" : "not converged";
    }
    snapshot->millis = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return snapshot;
  };
  return worker_.Request(std::move(job));
}

}  // namespace apprentice::tasks::gridworld
