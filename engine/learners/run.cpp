#include "engine/learners/run.h"

#include <sys/resource.h>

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

}  // namespace

Result<std::unique_ptr<Learner>> BuildRegistryLearner(const LearnerRun& run) {
  return MakeLearner(run.learner_id, run.params, ProblemOf(run));
}

Result<std::unique_ptr<Learner>> BuildRegistryLearner(const LearnerRun& run, const LearnerInfo& info) {
  return MakeLearner(info, run.params, ProblemOf(run));
}

void StartRun(LearnerRun& run, std::unique_ptr<Learner> learner, bool paused) {
  if (!run.runner) run.runner = std::make_unique<LearnerRunner>();
  run.runner->Start(std::move(learner), paused);
  // the learner thread yields the cores to the frame (and llvmpipe's render threads): on Linux a
  // thread's nice value is its own, and commands run on the learner thread before its next iteration
  run.runner->Post([](Learner&) { (void)setpriority(PRIO_PROCESS, 0, 10); });
  run.snapshot = run.runner->Latest();
}

}  // namespace apprentice::learners
