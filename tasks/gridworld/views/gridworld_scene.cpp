// The gridworld's scene overlay (gui/task_views.h): the colour scale or terrain swatches under the
// world, and the learned paths (the run's at the timeline's iteration, Compare's), labelled — ImGui
// drawing the task's DrawList cannot express.

#include <imgui.h>
#include <imgui_internal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gui/task_views.h"
#include "gui/views/learning_plots.h"
#include "gui/views/view.h"
#include "tasks/gridworld/learning.h"
#include "tasks/gridworld/session.h"

namespace apprentice::gui {

namespace gw = tasks::gridworld;
using gw::CellFill;
using gw::DemoColor;
using gw::GridworldTask;
using gw::Tool;

namespace {

std::string Format(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, std::abs(v) >= 100 ? "%.0f" : "%.2g", v);
  if (std::abs(v) < 100 && std::abs(v) >= 1) std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

// a box in a corner of the scene with a colour bar or terrain swatches; returns the box drawn
// (lo == hi when none)
ImRect DrawLegend(const GridworldTask& grid, const ImVec2& lo, const ImVec2& hi) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float font = ImGui::GetFontSize();
  const float pad = font * 0.5f;
  const ImU32 bg = IM_COL32(255, 255, 255, 235), fg = IM_COL32(20, 20, 20, 255);
  const CellFill fill = grid.overlays().fill;
  if (fill == CellFill::kTerrain) {
    const auto& terrains = grid.world().terrains;
    if (terrains.size() < 2) return ImRect(lo, lo);
    // one row of swatches, so the legend stays below the world
    const float row = font * 1.3f;
    float w = pad;
    for (const auto& t : terrains) w += font + pad * 0.6f + ImGui::CalcTextSize(t.name.c_str()).x + pad * 1.6f;
    const ImVec2 size(w, row + 2 * pad);
    const ImVec2 p(lo.x + pad, hi.y - size.y - pad);
    dl->AddRectFilled(p, ImVec2(p.x + size.x, p.y + size.y), bg, 6.0f);
    float x = p.x + pad;
    const float y = p.y + pad + (row - font) * 0.5f;
    for (const auto& t : terrains) {
      dl->AddRectFilled(ImVec2(x, y), ImVec2(x + font, y + font), t.color);
      dl->AddRect(ImVec2(x, y), ImVec2(x + font, y + font), fg);
      x += font + pad * 0.6f;
      dl->AddText(ImVec2(x, y), fg, t.name.c_str());
      x += ImGui::CalcTextSize(t.name.c_str()).x + pad * 1.6f;
    }
    return ImRect(p, ImVec2(p.x + size.x, p.y + size.y));
  }
  const gw::ColorScale& scale = grid.fill_scale();
  const char* caption = fill == CellFill::kReward ? "reward r(s) = w·φ(s)" : "value V*(s) under w";
  const float bar_w = std::min(font * 15.0f, (hi.x - lo.x) * 0.45f), bar_h = font * 0.9f;
  const ImVec2 size(bar_w + 2 * pad + font * 2.0f, font * 3.4f + 2 * pad);
  const ImVec2 p(lo.x + pad, hi.y - size.y - pad);
  dl->AddRectFilled(p, ImVec2(p.x + size.x, p.y + size.y), bg, 6.0f);
  dl->AddText(ImVec2(p.x + pad, p.y + pad), fg, caption);
  const float bx = p.x + pad + font, by = p.y + pad + font * 1.3f;
  const int steps = 64;
  for (int i = 0; i < steps; ++i) {
    const double v = scale.lo + (scale.hi - scale.lo) * (i + 0.5) / steps;
    dl->AddRectFilled(ImVec2(bx + bar_w * i / steps, by), ImVec2(bx + bar_w * (i + 1) / steps + 0.5f, by + bar_h),
                      scale.ColorOf(v));
  }
  dl->AddRect(ImVec2(bx, by), ImVec2(bx + bar_w, by + bar_h), fg);
  auto tick = [&](double v) {
    const float x = bx + static_cast<float>((v - scale.lo) / (scale.hi - scale.lo)) * bar_w;
    dl->AddLine(ImVec2(x, by + bar_h), ImVec2(x, by + bar_h + 4), fg, 1.5f);
    const std::string s = Format(v);
    const ImVec2 ts = ImGui::CalcTextSize(s.c_str());
    dl->AddText(ImVec2(x - ts.x * 0.5f, by + bar_h + 4), fg, s.c_str());
  };
  tick(scale.lo);
  tick(scale.hi);
  if (scale.diverging || (scale.lo < 0 && scale.hi > 0)) tick(0.0);
  return ImRect(p, ImVec2(p.x + size.x, p.y + size.y));
}

// Learned paths over the world: the main run's at the timeline's iteration ("learned path"
// overlay, black-outlined amber), then Compare's rollouts, each compared learner's path in its Compare
// colour (shifted a few pixels per learner so coinciding paths stay apart), and a legend naming them
// at the bottom right — above the cell legend `taken` when both would not fit side by side
void DrawRollouts(const ViewContext& ctx, const GridworldTask& grid, const ImVec2& lo, const ImVec2& hi,
                  const ImRect& taken) {
  const Workspace& ws = ctx.ws;
  const gw::GridWorld& world = grid.world();
  struct Entry {
    const LearnedPath* path;
    ImU32 color;
    std::string name;
  };
  std::vector<Entry> entries;
  // only paths over the world as it is: an edit since the run makes them stale
  auto current = [&](const LearnerRun& run) {
    const auto built = gw::GridworldOf(run);
    return built && run.document_version == grid.DocumentVersion() && built->width == world.width &&
           built->height == world.height;
  };
  const Learning& L = ws.learning();
  if (ws.overlays().learned_path && L.run() && current(*L.run()) && !L.SelectedPath().states.empty())
    entries.push_back({&L.SelectedPath(), IM_COL32(255, 204, 0, 255), "learned"});
  if (grid.overlays().rollouts) {
    const auto& runs = L.compare();
    for (int i = 0; i < static_cast<int>(runs.size()); ++i) {
      const LearnerRun& run = *runs[static_cast<size_t>(i)];
      if (run.path_done && current(run)) entries.push_back({&run.path, SeriesColor(i), run.learner_id});
    }
  }
  if (entries.empty()) return;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const Camera2D& camera = ctx.ws.camera();
  const float font = ImGui::GetFontSize(), pad = font * 0.5f;
  const float step = std::clamp(camera.pixels_per_unit * 0.12f, 1.5f, 5.0f);
  const float thick = std::clamp(camera.pixels_per_unit * 0.09f, 2.0f, 4.0f);
  const ImU32 outline = IM_COL32(20, 20, 20, 220);
  for (size_t j = 0; j < entries.size(); ++j) {
    const LearnedPath& path = *entries[j].path;
    if (path.states.empty()) continue;
    const float off = (static_cast<float>(j) - 0.5f * static_cast<float>(entries.size() - 1)) * step;
    std::vector<ImVec2> pts;
    for (engine::StateId s : path.states) {
      const gw::Cell c = world.CellOf(s);
      const Vec2 p = camera.WorldToScreen({c.x + 0.5f, c.y + 0.5f});
      pts.emplace_back(p.x + off, p.y - off);
    }
    const ImU32 col = entries[j].color;
    if (pts.size() >= 2) {
      dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), outline, 0, thick + 2.5f);
      dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), col, 0, thick);
    }
    // the start as a disc, the end as a ring (filled when it reaches the goal)
    const float r = thick * 1.6f;
    dl->AddCircleFilled(pts.front(), r + 1.5f, outline);
    dl->AddCircleFilled(pts.front(), r, col);
    dl->AddCircleFilled(pts.back(), r * 1.5f + 1.5f, outline);
    dl->AddCircleFilled(pts.back(), r * 1.5f, path.reaches_goal ? col : IM_COL32(255, 255, 255, 255));
    dl->AddCircle(pts.back(), r * 1.5f, col, 0, 2.0f);
  }
  // the legend
  const ImU32 bg = IM_COL32(255, 255, 255, 235), fg = IM_COL32(20, 20, 20, 255);
  // one row per path, no title, so three rows fit under the world beside the cell legend
  std::vector<std::string> rows;
  float w = 0.0f;
  for (const Entry& e : entries) {
    std::string row = e.name + " path: ";
    if (e.path->states.empty()) row += e.path->policy.empty() ? "none" : e.path->policy;
    else row += e.path->policy + (e.path->reaches_goal ? "" : " · misses the goal");
    w = std::max(w, font * 1.6f + pad + PlotText(nullptr, ImVec2(0, 0), 0, row));
    rows.push_back(std::move(row));
  }
  const float line = font * 1.25f;
  const ImVec2 size(w + 2 * pad, line * static_cast<float>(rows.size()) + 2 * pad - (line - font));
  float bottom = hi.y - pad;
  if (taken.GetWidth() > 0 && hi.x - pad - size.x < taken.Max.x + pad) bottom = taken.Min.y - pad;
  const ImVec2 p(std::max(lo.x + pad, hi.x - pad - size.x), bottom - size.y);
  dl->AddRectFilled(p, ImVec2(p.x + size.x, p.y + size.y), bg, 6.0f);
  for (size_t j = 0; j < rows.size(); ++j) {
    const float y = p.y + pad + line * static_cast<float>(j);
    const float cy = y + font * 0.5f;
    dl->AddLine(ImVec2(p.x + pad, cy), ImVec2(p.x + pad + font * 1.6f, cy), outline, 6.0f);
    dl->AddLine(ImVec2(p.x + pad, cy), ImVec2(p.x + pad + font * 1.6f, cy), entries[j].color, 3.5f);
    PlotText(dl, ImVec2(p.x + 2 * pad + font * 1.6f, y), fg, rows[j]);  // μ_E as a subscript
  }
}

void DrawOverlay(ViewContext& ctx, Task& task, Vec2 lo, Vec2 hi) {
  const auto* grid = dynamic_cast<const GridworldTask*>(&task);
  if (!grid) return;
  const ImVec2 p(lo.x, lo.y), q(hi.x, hi.y);
  const ImRect legend = DrawLegend(*grid, p, q);
  DrawRollouts(ctx, *grid, p, q, legend);
}

const bool kRegistered = RegisterTaskSceneOverlay("gridworld", &DrawOverlay);

}  // namespace

}  // namespace apprentice::gui
