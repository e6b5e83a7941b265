#pragma once
// How the parking lot draws itself onto an engine DrawList (STYLE.md §1): the lot (boundary,
// obstacles, lanes with their directions, goal spots, the start), the car at a pose (body, wheels,
// heading) and a path (forward and reverse in different colours, cusps marked). World units are
// metres, x east, y north. No GL, no ImGui: the GUI renders the DrawList.

#include <cstdint>

#include "engine/draw_list.h"
#include "engine/palette.h"
#include "tasks/parking_lot/features.h"
#include "tasks/parking_lot/lot.h"

namespace apprentice::tasks::parking {

/// Colours of the parking-lot drawings (0xAABBGGRR). Thread contract: a value.
struct LotDrawStyle {
  uint32_t ground = engine::PackRgba(235, 235, 230);
  uint32_t boundary = engine::PackRgba(40, 40, 40);
  uint32_t car_obstacle = engine::PackRgba(150, 160, 175);
  uint32_t other_obstacle = engine::PackRgba(120, 170, 110);
  uint32_t outline = engine::PackRgba(60, 60, 60);
  uint32_t lane = engine::PackRgba(230, 190, 60);
  uint32_t goal = engine::PackRgba(40, 160, 60);
  uint32_t car = engine::PackRgba(30, 100, 220);
  uint32_t wheel = engine::PackRgba(20, 20, 20);
  uint32_t forward = engine::PackRgba(30, 100, 220);
  uint32_t reverse = engine::PackRgba(220, 60, 40);
  uint32_t cusp = engine::PackRgba(250, 200, 0);
  uint32_t windscreen = engine::palette::kInk;  ///< marks the car's front third
  uint32_t headlight = engine::palette::kGoal;  ///< the two lights on the front bumper
};

/// The lot: the ground (the boundary triangulated) and its outline, every obstacle (triangles,
/// since DrawList polygons are convex, plus an outline), each lane as a segment with an arrow
/// head at its end when one-way, each goal spot as an outlined footprint with its name, and the
/// start as the car's outline.
void DrawLot(const Lot& lot, engine::DrawList* out, const LotDrawStyle& style = {});

/// The car at `pose`: the body (one polygon, the footprint), four wheels (small polygons at the
/// corners of the wheelbase, the front ones turned by `steer` · 30°), the front marked by a
/// windscreen (a dark trapezoid in the front half) and two headlights on the front bumper, and a
/// heading segment from the centre to the front bumper.
void DrawCar(const CarShape& car, const Pose& pose, uint32_t color, engine::DrawList* out, double steer = 0.0,
             const LotDrawStyle& style = {});

/// A path: one polyline per run of one direction (forward and reverse coloured differently) and a
/// disc at every cusp.
void DrawPath(const Path& path, engine::DrawList* out, const LotDrawStyle& style = {});

}  // namespace apprentice::tasks::parking
