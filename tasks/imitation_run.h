#pragma once
// An imitation learning run for any task that offers an Environment (Task::MakeEnvironment, and
// MakeExpert / Human where it has them; docs/imitation.md, "Learners"): the ImitationProblem
// built from the task's current document, the learner made through its registry entry, and a
// LearnerRun that keeps what the learner refers to (the person, the live learner) in its
// task_data as an ImitationRunData. Tasks call it from BuildRun for learners whose requirements
// say `environment`; `apprentice imitate` (cli/imitate_command.cpp) calls it for every task.
//
// Demonstrations: the ones given, else none — the learner then lets the expert drive its first
// episodes and records them as demonstrations (dagger_family.h).
//
// Thread contract: built on the UI (or main) thread; then learners::LearnerRun's.

#include <memory>
#include <optional>
#include <string>

#include "engine/imitation/dataset.h"
#include "engine/imitation/learner.h"
#include "engine/imitation/scripted_person.h"
#include "engine/learners/registry.h"
#include "engine/learners/run.h"
#include "tasks/task.h"

namespace apprentice::tasks {

/// What a host may choose beyond the learner's parameters.
struct ImitationRunOptions {
  /// The person at the keyboard (not owned; must outlive the run); null: HG-DAgger gets a
  /// ScriptedPerson acting with the task's expert (`script`), the others nobody.
  imitation::Person* person = nullptr;
  imitation::PersonScript script = DefaultScript();
  /// Always make a scripted person when `person` is null (not only for HG-DAgger).
  bool scripted_person_for_all = false;
  /// nullopt: DefaultImitationPolicy; the learner's "policy"/"members" parameters override it
  std::optional<imitation::PolicySpec> policy;
  imitation::Dataset demonstrations;
  uint64_t seed = 1;
  double steps_per_second = 0.0;
  /// HG-DAgger's default watcher: grabs control after 2 robot steps that differ from the
  /// expert's action (‖Δa‖² > 0.25 in action-vector terms) and holds it for 10 steps.
  static imitation::PersonScript DefaultScript();
};

/// What the run keeps beside the learner (TaskData<ImitationRunData>(run)).
struct ImitationRunData {
  std::unique_ptr<imitation::Person> owned_person;  ///< the scripted person, when one was made
  imitation::Person* person = nullptr;              ///< the person in the problem (may be null)
  /// The learner (owned by the run's runner once started): its Live(), LatestDataset() and
  /// LearnedPolicy() are safe from any thread while the run lives.
  const imitation::ImitationLearner* learner = nullptr;
};

/// The default policy class for an environment: knn for discrete actions (cheap, exact on the
/// states it has seen), an MLP for continuous ones.
imitation::PolicySpec DefaultImitationPolicy(const imitation::Environment& env);

/// Builds the run of `info` (an imitation learner) on `task`'s current document. Fails with a
/// message a teacher can act on: no environment, no expert where one is needed, bad parameters.
Result<learners::BuiltRun> BuildImitationRun(const Task& task, const learners::LearnerInfo& info,
                                             const learners::ParamValues& params, uint64_t document_version,
                                             ImitationRunOptions options = {});

}  // namespace apprentice::tasks
