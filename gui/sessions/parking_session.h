#pragma once
// The parking-lot task in the workbench (tasks/parking_lot): see parking_session.cpp.

#include <memory>
#include <vector>

#include "gui/task_session.h"

namespace apprentice::gui {

class View;

/// A session on the shipped training lot.
std::unique_ptr<TaskSession> MakeParkingSession();
/// Its side-panel tabs (gui/views/parking_views.cpp), the Learn tab among them.
std::vector<std::unique_ptr<View>> MakeParkingViews();

}  // namespace apprentice::gui
