#include "engine/learners/learner.h"

namespace apprentice::learners {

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
