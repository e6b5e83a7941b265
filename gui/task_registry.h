#pragma once
// The tasks the workbench offers (Task menu, `task ID` in scripts): the built-in gridworld and
// the TaskSessions of the other tasks, each with the side-panel tabs it shows.

#include <memory>
#include <string>
#include <vector>

#include "gui/task_session.h"
#include "gui/views/view.h"

namespace apprentice::gui {

/// One task. Thread contract: immutable.
struct TaskInfo {
  std::string id;     ///< "gridworld", "parking-lot", "terrain"
  std::string label;  ///< the Task menu's entry
  /// A new session on the task's default preset; null for the gridworld (built into Workspace).
  std::unique_ptr<TaskSession> (*make)();
  /// The side panel's tabs in order (the shared Learn tab, MakeLearnerView, among them).
  std::vector<std::unique_ptr<View>> (*views)();
};

/// Every task, the gridworld first.
const std::vector<TaskInfo>& Tasks();
/// The task `id`, or null.
const TaskInfo* FindTask(const std::string& id);
/// "gridworld, parking-lot, terrain" (for messages).
std::string TaskIds();

/// A file of the shipped assets/ folder: under $APPRENTICE_ASSETS when set, else under the source
/// tree's assets/ the workbench was built from ("parking_lot/training.json").
std::string AssetPath(const std::string& relative);

}  // namespace apprentice::gui
