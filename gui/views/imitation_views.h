#pragma once
// What the workbench draws of a running imitation learner (docs/workbench.md, "Imitation"): over
// the scene, the states visited (LiveFrame::visits) coloured by who acted (the distribution-shift picture), the
// environment now, a badge saying who is in control, the key help while the person drives, and,
// when the robot asks for help, a banner with the reason and a flashing frame; in the Learn tab,
// the live gauges. ImGui only, UI thread; the frame and the data set are immutable snapshots.

#include <imgui.h>

#include <memory>
#include <string>
#include <vector>

#include "engine/imitation/learner.h"
#include "gui/imitation.h"
#include "gui/render/camera.h"
#include "gui/render/draw_list_renderer.h"
#include "gui/views/success_effort.h"
#include "tasks/task.h"

namespace apprentice::gui {

/// What the scene overlay needs.
struct ImitationSceneInput {
  const imitation::LiveFrame* frame = nullptr;    ///< never null when drawn
  const KeyboardPerson* person = nullptr;         ///< the key help and "you have control"
  float caption_bottom = 0.0f;                    ///< screen y under the scene's caption
  /// Screen y of the badge's top: beside the caption when both fit on its row, else under it
  /// (the scene view then fits the world below the badge: BadgeSize).
  float badge_top = 0.0f;
};

/// Width and height of the who-is-in-control badge (two lines at the UI font).
ImVec2 ImitationBadgeSize(const imitation::LiveFrame& frame);

/// The data set's dots and the environment's drawing, in world coordinates (under the caption,
/// legend and badges: call it where the task's drawing is rendered).
void DrawImitationWorld(const ImitationSceneInput& in, const Camera2D& camera, DrawListRenderer& renderer,
                        ImDrawList* dl, engine::DrawList* scratch);
/// The badge, the key help, the request banner and the flashing frame, over the scene [lo, hi].
void DrawImitationOverlay(const ImitationSceneInput& in, ImVec2 lo, ImVec2 hi);
/// The legend entries the dots add (after the task's own): those of the actors whose dots `in`
/// draws (none before any state is placed).
std::vector<tasks::LegendEntry> ImitationLegend(const ImitationSceneInput& in);

/// The gauges of `frame` in the current window, `width` wide: novelty and risk against their
/// thresholds over the recent steps (x: steps before now), who was in control, interventions by
/// cause, the intervention rate against α, the data set's size and the policy's loss. Wide
/// enough, the time plots (each `height`/2 tall) stand beside the rest; else all in one column.
void ImitationGauges(const char* id, const imitation::LiveFrame& frame, float width, float height);


}  // namespace apprentice::gui
