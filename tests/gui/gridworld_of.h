#pragma once
// Tests of the workbench reach the gridworld's own state through its Task instance.

#include "gui/workspace.h"
#include "tasks/gridworld/learning.h"
#include "tasks/gridworld/session.h"

namespace apprentice::gui {

namespace gw = tasks::gridworld;
using gw::CellFill;
using gw::GridworldTask;
using gw::Tool;

/// The gridworld instance of `ws` (created at start and kept while other tasks are active).
inline GridworldTask& Grid(const Workspace& ws) { return dynamic_cast<GridworldTask&>(*ws.FindTask("gridworld")); }

}  // namespace apprentice::gui
