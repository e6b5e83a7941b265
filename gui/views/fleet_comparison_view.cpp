// Fleet mode's comparison page (fleet_views.h; docs/fleet.md, "The workbench"): a session of each
// condition side by side, the plots `apprentice fleet --condition both` writes as PNGs —
// cumulative tasks completed, the person's time at the robots and the concentration pairs found
// over the session, one line per condition (Okabe–Ito blue robot-gated, vermillion human-gated) —
// and the headline numbers beneath. Fed from session files (fleet compare) or the workbench's
// last finished session of each condition. ImGui only, UI thread.

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "gui/views/fleet_views.h"
#include "gui/views/plot_canvas.h"
#include "gui/views/plot_math.h"

namespace apprentice::gui {

namespace im = imitation;
using namespace plot_canvas;

namespace {

// who decides when a person takes over: the robot (its blue) or the person (theirs), engine/palette.h
constexpr ImU32 kRobotGated = engine::palette::kRobot, kHumanGated = engine::palette::kPerson;

using Value = double (*)(const im::FleetTimelinePoint&);

void Curve(const char* title, const char* y_label, Value value, const im::FleetMetrics* robot,
           const im::FleetMetrics* human, ImVec2 lo, ImVec2 hi) {
  namespace pm = plot;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const Palette pal = CurrentPalette();
  const float font = ImGui::GetFontSize(), line = font * 1.3f;
  dl->AddText(ImVec2(lo.x + 4, lo.y), pal.text, title);
  double x_hi = 0.0, y_hi = 0.0;
  for (const im::FleetMetrics* m : {robot, human})
    if (m)
      for (const im::FleetTimelinePoint& p : m->timeline) x_hi = std::max(x_hi, p.minute), y_hi = std::max(y_hi, value(p));
  const pm::Range yr{0.0, y_hi > 0 ? y_hi * 1.05 : 1.0};
  const float top = lo.y + line * 1.2f, bottom = hi.y - line * 2.2f;
  std::vector<double> yt = pm::NiceTicks(yr, std::max(2, std::min(6, static_cast<int>((bottom - top) / (font * 2.2f)))));
  std::vector<std::string> yl;
  for (double v : yt) yl.push_back(pm::FormatTick(v, yt.size() > 1 ? yt[1] - yt[0] : 1.0));
  float widest = 0.0f;
  for (const auto& s : yl) widest = std::max(widest, ImGui::CalcTextSize(s.c_str()).x);
  // the y axis' name, above its tick labels
  dl->AddText(ImVec2(lo.x + 4, top), pal.caption, y_label);
  const ImVec2 p0(lo.x + std::max(widest + 12.0f, 16.0f), top + line), p1(hi.x - 12.0f, bottom);
  const pm::Range xr{0.0, x_hi > 0 ? x_hi : 1.0};
  std::vector<double> xt = pm::NiceTicks(xr, std::max(2, static_cast<int>((p1.x - p0.x) / (font * 3.5f))));
  std::vector<std::string> xl;
  for (double v : xt) xl.push_back(pm::FormatTick(v, xt.size() > 1 ? xt[1] - xt[0] : 1.0));
  const double x_max = std::max(xr.hi, xt.empty() ? xr.hi : xt.back());
  const double y_max = std::max(yr.hi, yt.empty() ? yr.hi : yt.back());
  const float inset = 4.0f;
  const auto x_of = [&](double v) { return static_cast<float>(p0.x + inset + v / x_max * (p1.x - p0.x - 2 * inset)); };
  const auto y_of = [&](double v) { return static_cast<float>(p1.y - inset - v / y_max * (p1.y - p0.y - 2 * inset)); };
  Axes(dl, pal, p0, p1, xt, xl, yt, yl, x_of, y_of);
  const char* x_label = "simulated minutes";
  const float xw = ImGui::CalcTextSize(x_label).x;
  dl->AddText(ImVec2((p0.x + p1.x - xw) * 0.5f, p1.y + line * 1.0f), pal.text, x_label);
  dl->PushClipRect(ImVec2(p0.x - 1, p0.y - 1), ImVec2(p1.x + 1, p1.y + 1), true);
  for (const auto& [m, colour] : {std::pair{robot, kRobotGated}, std::pair{human, kHumanGated}}) {
    if (!m) continue;
    std::vector<ImVec2> pts;
    for (const im::FleetTimelinePoint& p : m->timeline) pts.push_back(ImVec2(x_of(p.minute), y_of(value(p))));
    StyledPolyline(dl, pts, colour, m == robot ? LineStyle::kSolid : LineStyle::kDashed);
  }
  dl->PopClipRect();
}

std::string Row(const char* name, const char* fmt, double r, double h) {
  char b[160];
  char rs[40], hs[40];
  std::snprintf(rs, sizeof rs, fmt, r);
  std::snprintf(hs, sizeof hs, fmt, h);
  std::string change = "";
  if (h != 0.0) {
    char c[40];
    std::snprintf(c, sizeof c, "%+.0f %%", 100.0 * (r - h) / std::abs(h));
    change = c;
  }
  std::snprintf(b, sizeof b, "%s|%s|%s|%s", name, rs, hs, change.c_str());
  return b;
}

}  // namespace

void ShowFleetComparison(ViewContext& ctx, FleetMode& fleet) {
  (void)ctx;
  const im::FleetMetrics* robot = fleet.compared(im::FleetCondition::kRobotGated);
  const im::FleetMetrics* human = fleet.compared(im::FleetCondition::kHumanGated);
  const Palette pal = CurrentPalette();
  const float font = ImGui::GetFontSize();
  Heading("Fleet comparison: robot-gated (ThriftyDAgger) against human-gated (HG-DAgger)");
  // the legend and where each session comes from
  for (const auto& [m, colour, name] : {std::tuple{robot, kRobotGated, "robot-gated"}, std::tuple{human, kHumanGated, "human-gated"}}) {
    const ImVec2 p = ImGui::GetCursorScreenPos();
    ImGui::GetWindowDrawList()->AddLine(ImVec2(p.x, p.y + font * 0.55f), ImVec2(p.x + font * 2.0f, p.y + font * 0.55f), colour,
                                        m == robot ? 3.0f : 2.0f);
    ImGui::Dummy(ImVec2(font * 2.3f, font));
    ImGui::SameLine();
    if (m) {
      ImGui::Text("%s: %s, %d robots, seed %llu, %.1f simulated min%s", name, m->task.c_str(), m->robots,
                  static_cast<unsigned long long>(m->seed), m->minutes, m == robot ? " (solid)" : " (dashed)");
    } else {
      ImGui::TextDisabled("%s: no session yet (run one in Fleet mode, or fleet compare FILE FILE)", name);
    }
  }
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float table_h = ImGui::GetFrameHeightWithSpacing() * 8.0f + font * 2.0f;  // 7 rows, the note
  const float plots_h = std::max(font * 12.0f, avail.y - table_h);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float gap = font, w = (avail.x - 2 * gap) / 3.0f;
  const struct {
    const char* title;
    const char* y;
    Value value;
  } curves[] = {
      {"Tasks completed (whole fleet)", "tasks", [](const im::FleetTimelinePoint& p) { return double(p.successes); }},
      {"The person's time at the robots", "seconds", [](const im::FleetTimelinePoint& p) { return p.human_seconds; }},
      {"Concentration pairs found", "pairs", [](const im::FleetTimelinePoint& p) { return double(p.side_pairs); }},
  };
  for (int k = 0; k < 3; ++k) {
    const ImVec2 lo(origin.x + k * (w + gap), origin.y);
    Curve(curves[k].title, curves[k].y, curves[k].value, robot, human, lo, ImVec2(lo.x + w, lo.y + plots_h));
  }
  ImGui::Dummy(ImVec2(avail.x, plots_h));
  if (!robot || !human) return;
  // the headline numbers, as study.json's summary (a single session each)
  if (ImGui::BeginTable("fleet-compare", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerH)) {
    // the metric's name whole; the numbers share the rest
    ImGui::TableSetupColumn("metric", ImGuiTableColumnFlags_WidthFixed,
                            ImGui::CalcTextSize("the person's time at the robots (s)").x + font);
    ImGui::TableSetupColumn("robot-gated", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableSetupColumn("human-gated", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableSetupColumn("change", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableHeadersRow();
    const std::string rows[] = {
        Row("interventions", "%.0f", robot->interventions, human->interventions),
        Row("the person's time at the robots (s)", "%.1f", robot->human_seconds, human->human_seconds),
        Row("concentration pairs", "%.0f", robot->side_pairs, human->side_pairs),
        Row("throughput (tasks / robot / min)", "%.2f", robot->throughput, human->throughput),
        Row("robot idle time (s)", "%.1f", robot->idle_seconds, human->idle_seconds),
        Row("autonomous success", "%.3f", robot->autonomous_success_rate, human->autonomous_success_rate),
    };
    for (const std::string& r : rows) {
      ImGui::TableNextRow();
      size_t from = 0;
      for (int c = 0; c < 4; ++c) {
        const size_t bar = r.find('|', from);
        ImGui::TableSetColumnIndex(c);
        ImGui::TextUnformatted(r.substr(from, bar == std::string::npos ? std::string::npos : bar - from).c_str());
        from = bar == std::string::npos ? r.size() : bar + 1;
      }
    }
    ImGui::EndTable();
  }
  ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(pal.caption), "change: (robot-gated - human-gated) / human-gated");
}

}  // namespace apprentice::gui
