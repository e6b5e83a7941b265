#pragma once
// Fleet mode's screen (fleet_view.cpp) and its comparison page (fleet_comparison_view.cpp).
// ImGui only, UI thread.

#include "engine/draw_list.h"
#include "gui/fleet_mode.h"
#include "gui/views/view.h"

namespace apprentice::gui {

/// Fills the current window's content region with the tiles and the side panel; feeds the keys
/// to the fleet's person and advances a live session. `world` is scratch for the task's drawing.
void ShowFleetMode(ViewContext& ctx, FleetMode& fleet, engine::DrawList* world);
/// The comparison page: a session of each condition, the CLI's three plots and the headline
/// numbers (fleet_comparison_view.cpp).
void ShowFleetComparison(ViewContext& ctx, FleetMode& fleet);
/// The View menu's items: Fleet mode with 3 robots in either condition, and leaving it.
void FleetModeMenuItems(ViewContext ctx);

}  // namespace apprentice::gui
