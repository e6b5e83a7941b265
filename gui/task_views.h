#pragma once
// The side-panel tabs of each task. A task with a panel of its own registers its ImGui views from
// its folder (tasks/NAME/views/, a library the workbench links whole) with a static
//   const bool kRegistered = gui::RegisterTaskViews("ID", &MakeViews);
// so gui/ names no task. A task that registers none gets the shared Learn tab alone. A scene
// overlay and View-menu items register the same way.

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

/// ImGui drawing over a task's scene, after its legend and before Teach's banner (the scene's clip
/// rectangle is pushed; `lo`, `hi`: its corners on the screen): what a DrawList cannot say, such
/// as a colour scale with its ticks or labelled paths.
using TaskSceneOverlay = void (*)(ViewContext& ctx, tasks::Task& task, Vec2 lo, Vec2 hi);
bool RegisterTaskSceneOverlay(const std::string& id, TaskSceneOverlay draw);
/// The overlay of task `id`, or null.
TaskSceneOverlay FindTaskSceneOverlay(const std::string& id);

/// Items of the View menu for task `id`, drawn at its top (ImGui::MenuItem calls).
using TaskViewMenu = void (*)(ViewContext& ctx, tasks::Task& task);
bool RegisterTaskViewMenu(const std::string& id, TaskViewMenu menu);
/// The View-menu items of task `id`, or null.
TaskViewMenu FindTaskViewMenu(const std::string& id);

}  // namespace apprentice::gui
