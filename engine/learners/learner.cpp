#include "engine/learners/learner.h"

namespace apprentice::learners {

LearnedResult SinglePolicyResult(Eigen::VectorXd weights, bool converged,
                                 std::shared_ptr<const engine::Policy> policy,
                                 const Eigen::VectorXd& mu) {
  LearnedResult out;
  out.weights = std::move(weights);
  out.converged = converged;
  if (policy) {
    out.policies = {std::move(policy)};
    out.policy_mu = {mu};
    out.lambda = Eigen::VectorXd::Ones(1);
    out.mu_mix = mu;
    out.closest_single = 0;
  }
  return out;
}

Status RunToCompletion(Learner& learner, std::stop_token stop,
                       const std::function<void(const IterationRecord&)>& on_record) {
  while (!learner.Done()) {
    if (stop.stop_requested()) return Error{"cancelled"};
    Result<std::shared_ptr<const IterationRecord>> r = learner.Step(stop);
    if (!r) return r.error();
    if (on_record) on_record(**r);
  }
  return Status::Ok();
}

}  // namespace apprentice::learners
