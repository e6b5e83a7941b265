#pragma once
// The terrain and quadruped task in the workbench (tasks/terrain): see terrain_session.cpp.

#include <memory>
#include <vector>

#include "gui/task_session.h"

namespace apprentice::gui {

class View;

/// A session on the shipped training board.
std::unique_ptr<TaskSession> MakeTerrainSession();
/// Its side-panel tabs (gui/views/terrain_views.cpp), the Learn tab among them.
std::vector<std::unique_ptr<View>> MakeTerrainViews();

}  // namespace apprentice::gui
