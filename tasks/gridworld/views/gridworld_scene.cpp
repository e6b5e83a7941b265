// The gridworld's scene overlay (gui/task_views.h): the colour scale or terrain swatches under the
// world, and the learned paths (the run's at the timeline's iteration, Compare's), labelled — ImGui
// drawing the task's DrawList cannot express.

#include <imgui.h>
#include <imgui_internal.h>

#include <algorithm>
#include <cmath>
#include <cfloat>
#include <cstdio>

#include "engine/palette.h"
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

// The marks of the scene that the cell legend does not name, each drawn as the scene draws it
struct Mark {
  enum class Kind { kLine, kStart, kGoal, kSquare } kind;
  ImU32 color;
  std::string label;
};

std::vector<Mark> SceneMarks(const GridworldTask& grid) {
  std::vector<Mark> out;
  if (grid.overlays().demos && !grid.doc().demos.trajectories.empty())
    out.push_back({Mark::Kind::kLine, engine::palette::kDemonstration,
                   grid.doc().demos.trajectories.size() == 1 ? "demonstration" : "demonstrations"});
  if (!grid.recorder().Empty()) out.push_back({Mark::Kind::kLine, engine::palette::kRecording, "recording"});
  if (!grid.world().starts.empty()) out.push_back({Mark::Kind::kStart, engine::palette::kStart, "start"});
  if (grid.world().goal) out.push_back({Mark::Kind::kGoal, engine::palette::kGoal, "goal"});
  if (grid.hovered()) out.push_back({Mark::Kind::kSquare, engine::palette::kHover, "cell under the pointer"});
  return out;
}

// a mark's swatch, font-sized, its left edge at x and centred on cy
void DrawMarkSwatch(ImDrawList* dl, const Mark& m, float x, float cy, float font) {
  const ImU32 ink = engine::palette::kInk;
  const float w = font * 1.6f, r = font * 0.45f;
  const ImVec2 c(x + w * 0.5f, cy);
  switch (m.kind) {
    case Mark::Kind::kLine:
      dl->AddLine(ImVec2(x, cy), ImVec2(x + w, cy), m.color == ink ? IM_COL32(255, 255, 255, 255) : ink, 7.0f);
      dl->AddLine(ImVec2(x, cy), ImVec2(x + w, cy), m.color, 4.0f);
      break;
    case Mark::Kind::kStart: {
      dl->AddCircleFilled(c, r, m.color);
      dl->AddCircle(c, r, ink, 0, 1.5f);
      const float s = font * 0.65f;
      const ImVec2 ts = ImGui::GetFont()->CalcTextSizeA(s, FLT_MAX, 0.0f, "S");
      dl->AddText(ImGui::GetFont(), s, ImVec2(c.x - ts.x * 0.5f, c.y - ts.y * 0.5f), ink, "S");
      break;
    }
    case Mark::Kind::kGoal: {
      ImVec2 pts[10];
      for (int i = 0; i < 10; ++i) {
        const float a = static_cast<float>(-M_PI / 2 + i * M_PI / 5), rr = (i % 2 == 0) ? r * 1.15f : r * 0.5f;
        pts[i] = ImVec2(c.x + rr * std::cos(a), c.y + rr * std::sin(a));
      }
      for (int i = 0; i < 10; ++i) dl->AddTriangleFilled(c, pts[i], pts[(i + 1) % 10], m.color);
      dl->AddPolyline(pts, 10, IM_COL32(60, 40, 0, 255), ImDrawFlags_Closed, 1.5f);
      break;
    }
    case Mark::Kind::kSquare:
      dl->AddRectFilled(ImVec2(c.x - r, cy - r), ImVec2(c.x + r, cy + r), IM_COL32(150, 150, 150, 255));
      dl->AddRect(ImVec2(c.x - r, cy - r), ImVec2(c.x + r, cy + r), m.color, 0.0f, 0, 2.0f);
      break;
  }
}

// Learned paths over the world: the main run's at the timeline's iteration ("learned path"
// overlay, black-outlined, in the learner's blue), then Compare's rollouts, each compared learner's
// path in its Compare colour (shifted a few pixels per learner so coinciding paths stay apart), and
// a legend naming them and every other mark of the scene (demonstrations, the recording, the start,
// the goal, the pointer's cell) at the bottom right — above the cell legend `taken` when both would
// not fit side by side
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
    entries.push_back({&L.SelectedPath(), engine::palette::kLearner, "learned"});
  if (grid.overlays().rollouts) {
    const auto& runs = L.compare();
    for (int i = 0; i < static_cast<int>(runs.size()); ++i) {
      const LearnerRun& run = *runs[static_cast<size_t>(i)];
      if (run.path_done && current(run)) entries.push_back({&run.path, SeriesColor(i), run.learner_id});
    }
  }
  const std::vector<Mark> marks = SceneMarks(grid);
  if (entries.empty() && marks.empty()) return;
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
  // the marks flow in rows as wide as the room beside the cell legend (the whole scene when too little)
  const float beside = taken.GetWidth() > 0 ? hi.x - taken.Max.x - 3 * pad : hi.x - lo.x - 2 * pad;
  const float room = std::max(beside >= font * 12.0f ? beside : hi.x - lo.x - 2 * pad, w) - 2 * pad;
  std::vector<std::vector<size_t>> mark_rows;
  float row_w = 0.0f;
  for (size_t i = 0; i < marks.size(); ++i) {
    const float mw = font * 1.6f + pad * 0.6f + ImGui::CalcTextSize(marks[i].label.c_str()).x + pad * 1.2f;
    if (mark_rows.empty() || (row_w + mw > room + pad * 1.2f && !mark_rows.back().empty())) mark_rows.emplace_back(), row_w = 0.0f;
    mark_rows.back().push_back(i);
    row_w += mw;
    w = std::max(w, row_w - pad * 1.2f);
  }
  const float line = font * 1.25f;
  const size_t n_rows = rows.size() + mark_rows.size();
  const ImVec2 size(w + 2 * pad, line * static_cast<float>(n_rows) + 2 * pad - (line - font));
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
  for (size_t r = 0; r < mark_rows.size(); ++r) {
    const float y = p.y + pad + line * static_cast<float>(rows.size() + r);
    float x = p.x + pad;
    for (size_t i : mark_rows[r]) {
      DrawMarkSwatch(dl, marks[i], x, y + font * 0.5f, font);
      x += font * 1.6f + pad * 0.6f;
      dl->AddText(ImVec2(x, y), fg, marks[i].label.c_str());
      x += ImGui::CalcTextSize(marks[i].label.c_str()).x + pad * 1.2f;
    }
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
