#include "cli/task_commands.h"

#include <chrono>
#include <memory>
#include <sstream>

#include "engine/json_io.h"
#include "engine/learners/registry.h"
#include "engine/learners/results_io.h"
#include "engine/learners/run.h"

namespace apprentice::cli {
namespace {

using engine::Json;
using namespace tasks::batch;
namespace ln = learners;

// the scenario path's options of `learn`: the generic path takes the learner's parameters as
// name=value instead
constexpr const char* kScenarioLearnOptions[] = {"scenario", "iterations", "epsilon", "seed",
                                                 "rate",     "lambda",     "require-terminal"};

std::string Ids(const std::vector<ln::LearnerInfo>& learners) {
  std::string ids;
  for (const ln::LearnerInfo& l : learners) ids += (ids.empty() ? "" : ", ") + l.id;
  return ids;
}

std::string ParamNames(const ln::LearnerInfo& info) {
  std::string names;
  for (const ln::ParamSpec& p : info.params) names += (names.empty() ? "" : ", ") + p.name;
  return names.empty() ? "none" : names;
}

// the positional name=value words as the learner's parameters (ParseParam: numbers, on/off, choices)
ln::ParamValues ParseParams(const std::vector<std::string>& words, const ln::LearnerInfo& info) {
  ln::ParamValues values;
  for (const std::string& word : words) {
    const size_t eq = word.find('=');
    if (eq == std::string::npos || eq == 0)
      throw CommandError{"\"" + word + "\": learner parameters are name=value (" + info.id + ": " + ParamNames(info) + ")", 2};
    const std::string name = word.substr(0, eq);
    const ln::ParamSpec* spec = info.Param(name);
    if (!spec) throw CommandError{info.id + " has no parameter \"" + name + "\" (" + ParamNames(info) + ")", 2};
    Result<double> v = ln::ParseParam(*spec, word.substr(eq + 1));
    if (!v) throw CommandError{v.error().message, 2};
    values[name] = *v;
  }
  return values;
}

std::string ProgressLine(const std::string& id, const ln::IterationRecord& r) {
  std::ostringstream os;
  os << id << " iteration " << r.iteration << ": " << r.objective_name << " " << r.objective;
  for (const auto& [k, v] : r.extras) os << ", " << k << " " << v;
  os << ", " << r.seconds << " s" << (r.converged ? " (converged)" : "") << "\n";
  return os.str();
}

}  // namespace

const tasks::TaskInfo& TaskArg(const Args& args) {
  const std::string id = args.Get("task");
  const tasks::TaskInfo* task = tasks::FindTask(id);
  if (!task) throw CommandError{"unknown --task \"" + id + "\" (" + tasks::TaskIds() + ")", 2};
  return *task;
}

bool ServedByScenarioCommands(const tasks::TaskInfo& task) { return &task == &tasks::DefaultTask(); }

void RequireOption(const Args& args, const std::string& name, const std::string& value_name) {
  if (!args.Has(name)) throw CommandError{"missing --" + name + " " + value_name, 2};
}

void NoGenericCommand(const std::string& command, const tasks::TaskInfo& task) {
  std::string offered;
  if (task.commands)
    for (const TaskCommand& c : task.commands()) offered += (offered.empty() ? "" : ", ") + c.name;
  throw CommandError{command + " has no generic meaning for the task " + task.id + " yet; " +
                         (offered.empty() ? "it offers no batch commands of its own"
                                          : "its own batch commands: " + offered) +
                         " (see apprentice --help)",
                     2};
}

ln::ParamValues ParseLearnerParams(const std::vector<std::string>& words, const ln::LearnerInfo& info) {
  return ParseParams(words, info);
}

int LearnTask(const tasks::TaskInfo& info, const Args& args, std::ostream& out, std::ostream& err) {
  if (!info.make)
    throw CommandError{"the task " + info.id + " cannot be made outside the workbench yet; learn with its own "
                       "batch commands (see apprentice --help)", 2};
  for (const char* option : kScenarioLearnOptions)
    if (args.Has(option))
      throw CommandError{"--" + std::string(option) + " is an option of the " + tasks::DefaultTask().id +
                             "'s learn; with --task " + info.id + " pass the learner's parameters as name=value",
                         2};
  if (args.Has("preset") && args.Has("world")) throw CommandError{"--preset and --world exclude each other", 2};
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<tasks::Task> task = info.make();
  Json world;
  if (args.Has("world")) {
    Check(task->Open(args.Get("world")));
    world = Json{{"file", args.Get("world")}};
  } else {
    const std::vector<tasks::TaskPreset> presets = task->Presets();
    if (presets.empty()) throw CommandError{"the task " + info.id + " has no presets; pass --world FILE", 2};
    const std::string preset = args.Has("preset") ? args.Get("preset") : presets.front().id;
    bool known = false;
    std::string ids;
    for (const tasks::TaskPreset& p : presets) {
      known = known || p.id == preset;
      ids += (ids.empty() ? "" : ", ") + p.id;
    }
    if (!known) throw CommandError{"the task " + info.id + " has no preset \"" + preset + "\" (" + ids + ")", 2};
    Check(task->OpenPreset(preset));
    world = Json{{"preset", preset}};
  }
  const std::string demos_path = args.Get("demos");
  if (!demos_path.empty()) Check(task->OpenDemonstrations(demos_path));

  const std::string algo = args.Get("algo");
  const std::vector<ln::LearnerInfo> offered = task->Learners();
  const ln::LearnerInfo* learner_info = nullptr;
  for (const ln::LearnerInfo& l : offered)
    if (l.id == algo) learner_info = &l;
  if (!learner_info)
    throw CommandError{"the task " + info.id + " offers no learner \"" + algo + "\" (" + Ids(offered) + ")", 2};
  const ln::ParamValues params = ParseParams(args.Positional(), *learner_info);

  Result<ln::BuiltRun> built = task->BuildRun(*learner_info, params);
  if (!built) {
    // the task's message speaks to the workbench's user; say how to give it here
    const std::string hint = demos_path.empty() ? " (pass --demos FILE)" : "";
    throw CommandError{built.error().message + hint};
  }
  const ln::LearnerRun& run = *built->run;
  ln::Learner& learner = *built->learner;
  err << info.id << ": " << task->DocumentName() << ", " << algo << " with " << engine::DumpJson(ln::ParamsJson(*learner_info, params))
      << ", " << run.feature_names.size() << " features\n";
  Check(ln::RunToCompletion(learner, {}, [&](const ln::IterationRecord& r) { err << ProgressLine(algo, r); }));

  ln::LearningRun result;
  result.algorithm = learner_info->id;
  result.options = ln::ParamsJson(*learner_info, params);
  result.scenario = task->DocumentName();
  result.feature_names = run.feature_names;
  if (run.mdp) result.gamma = run.mdp->gamma;
  result.scaled = run.scaled;
  result.mu_expert = run.mu_expert;
  result.demonstrations = Json{{"file", demos_path}};
  if (!run.demonstrations.empty()) result.demonstrations["count"] = run.demonstrations.size();
  result.history = learner.History();
  result.learned = learner.Learned();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Json doc = ln::LearningRunToJson(result);
  doc["task"] = info.id;
  doc["world"] = world;
  if (!run.mdp) doc.erase("gamma");  // no discounting: the task's features are path-level
  if (run.true_weights.size())
    doc["true_weights"] = std::vector<double>(run.true_weights.data(), run.true_weights.data() + run.true_weights.size());
  if (args.Has("out")) {
    Check(engine::SaveJson(args.Get("out"), doc));
    err << "wrote " << args.Get("out") << "\n";
  }
  if (args.Has("csv")) Check(ln::SaveIterationRecordsCsv(args.Get("csv"), result.feature_names, result.mu_expert, result.history));
  out << engine::FormatJson(doc);
  return 0;
}

}  // namespace apprentice::cli
