#include "engine/learners/run.h"

#include <sys/resource.h>

#include "engine/imitation/learner.h"

namespace apprentice::learners {

namespace {

LearningProblem ProblemOf(const LearnerRun& run) {
  LearningProblem problem;
  problem.planner = run.planner.get();
  problem.mu_expert = run.mu_expert;
  problem.mdp = run.mdp.get();
  problem.demonstrations = &run.demonstrations;
  return problem;
}

// The runner's hold on a learner that LearnerRun::imitation shares: every call is forwarded.
class SharedLearner final : public Learner {
 public:
  explicit SharedLearner(std::shared_ptr<Learner> inner) : inner_(std::move(inner)) {}
  std::string Name() const override { return inner_->Name(); }
  Result<std::shared_ptr<const IterationRecord>> Step(std::stop_token stop) override { return inner_->Step(stop); }
  bool Done() const override { return inner_->Done(); }
  const std::vector<std::shared_ptr<const IterationRecord>>& History() const override { return inner_->History(); }
  LearnedResult Learned() const override { return inner_->Learned(); }

 private:
  std::shared_ptr<Learner> inner_;
};

}  // namespace

Result<std::unique_ptr<Learner>> BuildRegistryLearner(const LearnerRun& run) {
  return MakeLearner(run.learner_id, run.params, ProblemOf(run));
}

Result<std::unique_ptr<Learner>> BuildRegistryLearner(const LearnerRun& run, const LearnerInfo& info) {
  return MakeLearner(info, run.params, ProblemOf(run));
}

void StartRun(LearnerRun& run, std::unique_ptr<Learner> learner, bool paused) {
  if (!run.runner) run.runner = std::make_unique<LearnerRunner>();
  run.runner->Stop();  // the previous learner's thread ends before `imitation` lets it go
  run.imitation.reset();
  if (auto* imitating = dynamic_cast<imitation::ImitationLearner*>(learner.get())) {
    std::shared_ptr<Learner> shared(std::move(learner));
    run.imitation = std::shared_ptr<const imitation::ImitationLearner>(shared, imitating);
    learner = std::make_unique<SharedLearner>(std::move(shared));
  }
  run.runner->Start(std::move(learner), paused);
  // the learner thread yields the cores to the frame (and llvmpipe's render threads): on Linux a
  // thread's nice value is its own, and commands run on the learner thread before its next iteration
  run.runner->Post([](Learner&) { (void)setpriority(PRIO_PROCESS, 0, 10); });
  run.snapshot = run.runner->Latest();
}

}  // namespace apprentice::learners
