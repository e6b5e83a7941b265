#pragma once
// The side-panel tabs of each task. A task with a panel of its own registers its ImGui views from
// its folder (tasks/NAME/views/, a library the workbench links whole) with a static
//   const bool kRegistered = gui::RegisterTaskViews("ID", &MakeViews);
// so gui/ names no task. A task that registers none gets the shared Learn tab alone.

#include <memory>
#include <string>
#include <vector>

#include "gui/views/view.h"

namespace apprentice::gui {

using TaskViewsFactory = std::vector<std::unique_ptr<View>> (*)();

/// Registers the tabs of task `id` (true, for a static initialiser's value).
bool RegisterTaskViews(const std::string& id, TaskViewsFactory make);
/// The tabs of task `id`, in order.
std::vector<std::unique_ptr<View>> TaskViews(const std::string& id);

}  // namespace apprentice::gui
