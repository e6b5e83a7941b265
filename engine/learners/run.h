#pragma once
// One learning run as a host (the workbench, a script, a test) holds it: the learner's problem
// (feature names, μ_E, the planner, the tabular MDP where the task has one), what the task keeps
// beside it, and the LearnerRunner thread it runs on. A task builds it (tasks/task.h BuildRun);
// the host starts, steps and reads it without knowing which task built it.
//
// Thread contract: built on the UI thread; afterwards only `runner` touches the learner, and the
// UI reads its immutable snapshots.

#include <Eigen/Core>
#include <any>
#include <memory>
#include <string>
#include <vector>

#include "engine/learners/learner.h"
#include "engine/learners/learner_runner.h"
#include "engine/learners/planner.h"
#include "engine/learners/registry.h"
#include "engine/mdp.h"
#include "engine/result.h"
#include "engine/trajectory.h"

namespace apprentice::imitation {
class ImitationLearner;
}

namespace apprentice::learners {

using RecordPtr = std::shared_ptr<const IterationRecord>;

/// A learned behaviour's path over a tabular world (Compare's rollouts, the learned-path overlay):
/// the intended moves of one policy from the world's start. Thread contract: a value.
struct LearnedPath {
  std::vector<engine::StateId> states;  ///< from the start; empty: no policy to follow
  int policy_index = -1;                ///< which of LearnedResult::policies was followed
  /// Which policy, for the legend: "its policy", "π(4), closest to μ_E", "π(2), largest λ 0.41";
  /// ", most likely actions" is added for a stochastic policy.
  std::string policy;
  bool reaches_goal = false;            ///< ends on a terminal goal
};

/// One learning run and everything its learner refers to, kept alive while its thread runs.
/// Members are destroyed in reverse order, so the runner (declared last) joins its thread before
/// the planner and the task's data go.
struct LearnerRun {
  std::string learner_id;
  ParamValues params;
  std::vector<std::string> feature_names;
  Eigen::VectorXd mu_expert;     ///< in the planner's scaling
  bool scaled = true;            ///< μ multiplied by (1−γ)
  Eigen::VectorXd true_weights;  ///< empty when unknown
  int budget = 0;                ///< the iteration budget (for the progress bar)
  uint64_t document_version = 0; ///< of the document it was built from
  std::shared_ptr<const engine::TabularMdp> mdp;  ///< null for tasks without one
  std::vector<engine::Trajectory> demonstrations;
  /// Compare only: the learned behaviour's path, computed once when the run has ended; `path_done`
  /// says it was (tasks with a tabular world).
  LearnedPath path;
  bool path_done = false;
  /// Whatever the task's planner refers to or publishes (its world, its lot, its planned paths
  /// behind a mutex, …) as a std::shared_ptr<T> of the task's own type: TaskData<T> reads it back
  /// (null for a run another task built). Outlives `planner` and `runner`.
  std::any task_data;
  std::unique_ptr<Planner> planner;
  /// An imitation learner's live view (engine/imitation/learner.h: Live and LatestDataset may be
  /// called from any thread), set by StartRun; null for every other learner. It shares the
  /// learner with `runner`, so the last live frame stays readable after Stop (which drops the
  /// runner's hold); declared before `runner`, it lets the learner go only after the thread joined.
  std::shared_ptr<const imitation::ImitationLearner> imitation;
  /// The newest snapshot the UI has taken (never null once started).
  std::shared_ptr<const LearnerSnapshot> snapshot;
  std::unique_ptr<LearnerRunner> runner;  // last: joined first
};

/// The task data of `run` as a std::shared_ptr<T>, or null when the run holds another type.
template <typename T>
std::shared_ptr<T> TaskData(const LearnerRun& run) {
  const auto* p = std::any_cast<std::shared_ptr<T>>(&run.task_data);
  return p ? *p : nullptr;
}

/// A run and its learner, built on the UI thread and not started yet.
struct BuiltRun {
  std::unique_ptr<LearnerRun> run;
  std::unique_ptr<Learner> learner;
};

/// The default registry's learner for a run (MakeLearner over its planner, μ_E, demonstrations
/// and MDP).
Result<std::unique_ptr<Learner>> BuildRegistryLearner(const LearnerRun& run);
/// The same through `info`'s factory (a task's adjusted entry, e.g. the parking lot's MMP with its
/// "loss" parameter).
Result<std::unique_ptr<Learner>> BuildRegistryLearner(const LearnerRun& run, const LearnerInfo& info);

/// Starts `run` with `learner` on a new runner (paused: nothing runs until Resume/StepOnce). The
/// learner thread runs at a lower priority than the UI (nice 10). An imitation learner is shared
/// with `run.imitation` (the workbench reads its live frames).
void StartRun(LearnerRun& run, std::unique_ptr<Learner> learner, bool paused);

}  // namespace apprentice::learners
