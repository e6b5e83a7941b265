// GridworldTask: the draw layers (cells, arrows, the dynamic layer), the caption, the status
// text, the key help.

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/palette.h"
#include "tasks/gridworld/session.h"

namespace apprentice::tasks::gridworld {

using engine::PackRgba;

namespace {

namespace palette = engine::palette;
constexpr uint32_t kWhite = PackRgba(255, 255, 255);

void Append(const engine::DrawList& from, engine::DrawList* to) {
  to->fields.insert(to->fields.end(), from.fields.begin(), from.fields.end());
  to->polygons.insert(to->polygons.end(), from.polygons.begin(), from.polygons.end());
  to->polylines.insert(to->polylines.end(), from.polylines.begin(), from.polylines.end());
  to->segments.insert(to->segments.end(), from.segments.begin(), from.segments.end());
  to->discs.insert(to->discs.end(), from.discs.begin(), from.discs.end());
  to->texts.insert(to->texts.end(), from.texts.begin(), from.texts.end());
}

}  // namespace

// every demonstration in the one demonstration colour (engine/palette.h): the selected one is
// thicker and outlined in ink, not another hue (hues belong to learners)
uint32_t DemoColor(int index, bool selected) {
  (void)index, (void)selected;
  return palette::kDemonstration;
}

int GridworldTask::ArrowStride(float pixels_per_unit) {
  return std::max(1, static_cast<int>(std::ceil(26.0f / pixels_per_unit)));
}

std::array<engine::Vec2, 2> GridworldTask::Bounds() const {
  return {engine::Vec2{0, 0}, engine::Vec2{static_cast<float>(doc_.world.width), static_cast<float>(doc_.world.height)}};
}

void GridworldTask::Draw(engine::DrawList* out) {
  Update();  // the cached layers, for a host that did not tick this frame (the conformance suite)
  Append(fill_layer_, out);
  if (overlays_.arrows) Append(arrows_layer(ArrowStride(pixels_per_unit_)), out);
  Append(DynamicLayer(), out);
}

bool GridworldTask::DrawLayers(float pixels_per_unit, std::vector<const engine::DrawList*>* layers) {
  // no background fill: the frame's clear colour shows through (llvmpipe pays for every pixel filled)
  layers->push_back(&fill_layer_);
  if (overlays_.arrows) layers->push_back(&arrows_layer(ArrowStride(pixels_per_unit)));
  dynamic_ = DynamicLayer();
  layers->push_back(&dynamic_);
  return true;
}

SceneOptions GridworldTask::Scene() const {
  SceneOptions o;
  // the colour scale's box under the world, and one more row for the marks' legend beside it (the
  // demonstrations, the start, the goal: gridworld_scene.cpp) over the learned paths' rows
  o.bottom_margin_lines = 5.85f;
  o.left_drag_pans = tool_ == Tool::kPan;
  return o;
}

std::string GridworldTask::Caption() const {
  const GridWorld& world = doc_.world;
  std::string caption = world.name + "  ·  " + std::to_string(world.width) + "×" + std::to_string(world.height);
  switch (overlays_.fill) {
    case CellFill::kTerrain: caption += "  ·  terrain"; break;
    case CellFill::kReward: caption += "  ·  reward under " + WeightsSource(); break;
    case CellFill::kValue: caption += "  ·  value under " + WeightsSource(); break;
  }
  if (overlays_.arrows) caption += " + greedy policy";
  if (PlanPending() && (overlays_.fill == CellFill::kValue || overlays_.arrows)) caption += "  (planning…)";
  return caption;
}

std::string GridworldTask::StatusText() const {
  const GridWorld& w = doc_.world;
  if (!hovered_) return "tool: " + std::string(ToolName(tool_));
  char buf[160];
  const int t = w.TerrainAt(*hovered_);
  std::snprintf(buf, sizeof buf, "cell (%d, %d) · %s", hovered_->x, hovered_->y,
                t < static_cast<int>(w.terrains.size()) ? w.terrains[t].name.c_str() : "?");
  std::string left = buf;
  const engine::StateId s = w.StateOf(*hovered_);
  if (rewards_.size() == w.NumCells()) {
    std::snprintf(buf, sizeof buf, " · r = %.2f", rewards_[s]);
    left += buf;
  }
  if (plan_ && plan_->values.size() == w.NumCells()) {
    std::snprintf(buf, sizeof buf, " · V = %.2f", plan_->values[s]);
    left += buf;
  }
  return left;
}

std::vector<std::pair<std::string, std::string>> GridworldTask::KeyHelp() const {
  return {{"D  B  R  F  S  G  H", "tools: demonstrate, brush, rectangle, fill, start, goal, pan"},
          {"1 … 9", "terrain to paint"},
          {"← ↑ → ↓", "drive the demonstration one cell"},
          {"Enter  /  Esc  /  Backspace", "finish  /  cancel  /  step back the demonstration"},
          {"Delete  /  Space", "delete  /  replay the selected demonstration"},
          {"L  /  K", "learner: run or pause (Teach: next step)  /  one step"},
          {"T  W  V", "cells show terrain, reward heatmap, value function"},
          {"A  M  N", "toggle policy arrows, demonstrations, numbers"}};
}

void GridworldTask::RebuildFill() {
  const GridWorld& w = doc_.world;
  fill_layer_.Clear();
  terrain_layer_.Clear();
  DrawTerrain(w, document_version_, &terrain_layer_);
  engine::DrawList scalar;
  const Eigen::VectorXd* values = nullptr;
  if (overlays_.fill == CellFill::kReward || (overlays_.fill == CellFill::kTerrain && overlays_.numbers)) {
    values = rewards_.size() == w.NumCells() ? &rewards_ : nullptr;
    if (values) fill_scale_ = ColorScale::Fit(*values, true);
  } else if (overlays_.fill == CellFill::kValue) {
    values = plan_ && plan_->values.size() == w.NumCells() ? &plan_->values : nullptr;
    if (values) fill_scale_ = ColorScale::Fit(*values, false);
  }
  const bool scalar_fill = overlays_.fill != CellFill::kTerrain && values;
  if (scalar_fill) {
    DrawScalarField(w, *values, fill_scale_, ++field_version_, &fill_layer_);
    // keep the terrain's lines and border over the scalar colours
    fill_layer_.segments = terrain_layer_.segments;
    fill_layer_.polylines = terrain_layer_.polylines;
    if (w.terrains.size() > 1) DrawTerrainBoundaries(w, &fill_layer_);
  } else {
    fill_layer_ = terrain_layer_;
  }
  if (overlays_.numbers && values) {
    const std::vector<uint32_t>& bg = fill_layer_.fields.front().colors;
    DrawCellNumbers(w, *values, bg, 44.0f, &fill_layer_, overlays_.arrows ? 0.22f : 0.0f);
  }
  DrawMarkers(w, &fill_layer_);
}

const engine::DrawList& GridworldTask::arrows_layer(int stride) {
  const uint64_t plan_id = plan_ ? plan_->request : 0;
  const bool compact = overlays_.numbers && stride == 1;
  if (stride != arrows_stride_ || plan_id != arrows_plan_ || compact != arrows_compact_) {
    arrows_.Clear();
    if (plan_ && plan_->greedy.num_states() == doc_.world.NumCells())
      DrawPolicyArrows(doc_.world, plan_->greedy, stride, &arrows_, compact);
    arrows_stride_ = stride;
    arrows_compact_ = compact;
    arrows_plan_ = plan_id;
  }
  return arrows_;
}

engine::DrawList GridworldTask::DynamicLayer() const {
  engine::DrawList out;
  const GridWorld& w = doc_.world;
  if (overlays_.demos) {
    const auto& demos = doc_.demos.trajectories;
    for (int pass = 0; pass < 2; ++pass) {
      for (int i = 0; i < static_cast<int>(demos.size()); ++i) {
        const bool selected = i == selected_demo_;
        if (selected != (pass == 1)) continue;  // the selected one on top
        const uint32_t color = DemoColor(i, selected);
        DrawTrajectory(w, demos[i], selected ? palette::kInk : kWhite, selected ? 9.0f : 6.5f, &out);
        DrawTrajectory(w, demos[i], color, selected ? 5.5f : 3.5f, &out);
      }
    }
  }
  if (!recorder_.Empty()) {
    const engine::Trajectory t = recorder_.ToTrajectory(w);
    DrawTrajectory(w, t, kWhite, 9.0f, &out);
    DrawTrajectory(w, t, palette::kRecording, 5.0f, &out);
    DrawAgent(w, recorder_.Cells().back(), palette::kRecording, &out);
  }
  if (selected_demo_ >= 0 && (playing_ || timeline_ > 0)) {
    const auto& states = doc_.demos.trajectories[selected_demo_].states;
    const int i = std::clamp(static_cast<int>(timeline_), 0, static_cast<int>(states.size()) - 1);
    if (!states.empty()) DrawAgent(w, w.CellOf(states[i]), palette::kDemonstration, &out);
  }
  if (rect_anchor_ && rect_corner_) DrawCellRect(*rect_anchor_, *rect_corner_, PackRgba(255, 255, 255), 3.0f, &out);
  if (hovered_) DrawCellRect(*hovered_, *hovered_, palette::kHover, 2.0f, &out);
  return out;
}

}  // namespace apprentice::tasks::gridworld
