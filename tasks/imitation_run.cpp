// The generic imitation run (imitation_run.h).

#include "tasks/imitation_run.h"

#include "engine/imitation/dagger_family.h"
#include "engine/imitation/imitation_registry.h"

namespace apprentice::tasks {

imitation::PersonScript ImitationRunOptions::DefaultScript() {
  imitation::PersonScript s;
  s.answers = true;
  s.deviation = 0.25;
  s.patience = 2;
  s.hold = 10;
  return s;
}

imitation::PolicySpec DefaultImitationPolicy(const imitation::Environment& env) {
  imitation::PolicySpec spec;
  spec.kind = env.Actions().Discrete() ? "knn" : "mlp";
  spec.k = 1;
  return spec;
}

Result<learners::BuiltRun> BuildImitationRun(const Task& task, const learners::LearnerInfo& info,
                                             const learners::ParamValues& params, uint64_t document_version,
                                             ImitationRunOptions options) {
  if (!info.requirements.environment) return Error{info.id + " is not an imitation learner"};
  if (Status s = learners::CheckParams(info, params); !s) return s.error();
  std::unique_ptr<imitation::Environment> env = task.MakeEnvironment();
  if (!env) return Error{task.Id() + ": the current document gives no environment to drive in (is it valid, with a goal?)"};

  auto data = std::make_shared<ImitationRunData>();
  imitation::ImitationProblem problem;
  problem.expert = task.MakeExpert();
  problem.human = task.Human();
  problem.seed = options.seed;
  problem.steps_per_second = options.steps_per_second;
  problem.policy = options.policy ? *options.policy : DefaultImitationPolicy(*env);
  problem.demonstrations = std::move(options.demonstrations);
  data->person = options.person;
  if (!data->person && (info.id == "hg-dagger" || options.scripted_person_for_all)) {
    std::unique_ptr<imitation::Expert> its_expert = task.MakeExpert();
    if (!its_expert) return Error{info.id + ": " + task.Id() + " has no expert for the scripted person to act with"};
    data->owned_person = std::make_unique<imitation::ScriptedPerson>(std::move(its_expert), options.script);
    data->person = data->owned_person.get();
  }
  problem.person = data->person;
  problem.environment = std::move(env);

  learners::LearningProblem lp;
  lp.imitation = &problem;
  Result<std::unique_ptr<learners::Learner>> learner = learners::MakeLearner(info, params, lp);
  if (!learner) return learner.error();
  data->learner = dynamic_cast<const imitation::ImitationLearner*>(learner->get());

  auto run = std::make_unique<learners::LearnerRun>();
  run->learner_id = info.id;
  run->params = learners::DefaultParams(info);
  for (const auto& [k, v] : params) run->params[k] = v;
  run->budget = info.id == "bc" ? 1 : static_cast<int>(run->params.count("iterations") ? run->params.at("iterations") : 1);
  run->document_version = document_version;
  run->scaled = false;
  run->task_data = data;
  return learners::BuiltRun{std::move(run), std::move(*learner)};
}

}  // namespace apprentice::tasks
