#pragma once
// Every task the workbench, the CLI and the conformance suite offer, one line each in
// tasks/registry.cpp (the way the Box2D testbed registers its samples): id, label and a factory
// of a Task on its default preset, and the task's own batch commands. The gridworld is one of them.

#include <memory>
#include <string>
#include <vector>

#include "tasks/batch/command.h"
#include "tasks/task.h"

namespace apprentice::tasks {

/// One task. Thread contract: immutable.
struct TaskInfo {
  std::string id;     ///< "gridworld", "parking-lot", "terrain" (scripts: `task ID`)
  std::string label;  ///< the Task menu's entry
  /// A new task on its default preset (every registered task has one; the conformance suite checks).
  std::unique_ptr<Task> (*make)() = nullptr;
  /// The task's own batch subcommands (`apprentice parking-learn ...`; tasks/NAME/commands.h),
  /// listed under the task by `apprentice --help`; null: none.
  std::vector<batch::TaskCommand> (*commands)() = nullptr;
};

/// Every task, the gridworld first.
const std::vector<TaskInfo>& Tasks();
/// The task the CLI's scenario commands serve (generate, demonstrate, features, solve, and learn,
/// evaluate without --task): the first entry, the gridworld.
const TaskInfo& DefaultTask();
/// The task `id`, or null.
const TaskInfo* FindTask(const std::string& id);
/// "gridworld, parking-lot, terrain" (for messages).
std::string TaskIds();

}  // namespace apprentice::tasks
