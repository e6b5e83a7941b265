#pragma once
// `--task ID` for the general commands (learn, solve, evaluate): which task a command serves, and
// the generic `learn` of any registered task through the Task interface (tasks/task.h) alone.
//
// The default task (tasks::DefaultTask(), the gridworld) keeps the CLI's scenario-file commands
// (commands.cpp, learn_commands.cpp); every other task is reached through its registry entry:
// TaskInfo::make for `learn`, TaskInfo::commands for what it offers beside. No task is named here.

#include <ostream>
#include <string>
#include <vector>

#include "tasks/batch/command.h"
#include "tasks/registry.h"

namespace apprentice::cli {

/// The task `--task` names (its declared default: tasks::DefaultTask()). An unknown id is a usage
/// error (exit 2) listing the ids.
const tasks::TaskInfo& TaskArg(const tasks::batch::Args& args);

/// True when `task` is served by the CLI's own scenario commands (the default task).
bool ServedByScenarioCommands(const tasks::TaskInfo& task);

/// Throws the usage error (exit 2) for an option the command's scenario path requires.
void RequireOption(const tasks::batch::Args& args, const std::string& name, const std::string& value_name);

/// Throws the usage error (exit 2) that `command` has no generic meaning for `task` yet, naming the
/// batch commands the task offers instead.
[[noreturn]] void NoGenericCommand(const std::string& command, const tasks::TaskInfo& task);

/// The positional name=value words as `info`'s parameters (numbers, on/off, choices by name); a
/// malformed word or an unknown name is a usage error (exit 2) listing the parameters.
learners::ParamValues ParseLearnerParams(const std::vector<std::string>& words, const learners::LearnerInfo& info);

/// `apprentice learn --task ID [--preset P | --world FILE] [--demos FILE] --algo A [name=value ...]
/// [--out FILE] [--csv FILE]` for a task with a factory: opens the preset (default: its first) or
/// world, the demonstrations, builds the run (Task::BuildRun), steps the learner to completion on
/// this thread with a progress line per iteration on stderr, and prints the result document
/// (format apprentice.learning_result, with "task") on stdout; --out also writes it atomically.
int LearnTask(const tasks::TaskInfo& task, const tasks::batch::Args& args, std::ostream& out, std::ostream& err);

}  // namespace apprentice::cli
