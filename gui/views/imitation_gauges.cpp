// The imitation learner's live gauges (imitation_views.h), drawn with ImDrawList like the learning
// plots: novelty and risk against their thresholds over the recent steps (x: steps before now),
// the control strip (who was in control at each of those steps, in the actors' colours), the
// interventions by cause, the intervention rate against the target α, the data set's size and
// the policy's loss. Colours: the actors' (gui/imitation.h) only in the control strip; the
// request-for-help red only for thresholds; everything else neutral.

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gui/views/imitation_views.h"
#include "gui/views/plot_canvas.h"
#include "engine/plural.h"

namespace apprentice::gui {

using namespace plot_canvas;
namespace im = imitation;

namespace {

ImU32 Neutral(const Palette& pal) { return pal.dark ? IM_COL32(225, 225, 230, 255) : IM_COL32(45, 45, 50, 255); }
ImU32 Bar(const Palette& pal) { return pal.dark ? IM_COL32(150, 150, 160, 255) : IM_COL32(125, 125, 130, 255); }

// the x axis every time plot and the strip share: sample k of n at its place, now at the right
struct TimeAxis {
  float x0 = 0, x1 = 0;
  int n = 0;
  float X(int k) const { return n <= 1 ? x1 : x0 + (x1 - x0) * static_cast<float>(k) / static_cast<float>(n - 1); }
};

// the left margin every plot leaves for its tick labels
float LeftMargin() { return ImGui::CalcTextSize("0.000").x + 10.0f; }

// one labelled time plot of `value` (per sample) against `threshold` (per sample, a dashed line)
void TimePlot(ImDrawList* dl, const Palette& pal, const char* title, const char* threshold_name,
              const std::vector<im::GaugeSample>& g, double (*value)(const im::GaugeSample&),
              double (*threshold)(const im::GaugeSample&), ImVec2 origin, float width, float height) {
  const float font = ImGui::GetFontSize();
  const float left = LeftMargin();
  // the title line: the name and, in red, the threshold's
  const float tw = RichText(dl, origin, pal.text, title);
  RichText(dl, ImVec2(origin.x + tw + font, origin.y), HelpColor(), std::string("- - ") + threshold_name);
  const ImVec2 p0(origin.x + left, origin.y + font * 1.3f);
  const ImVec2 p1(origin.x + width - font, origin.y + height - font * 1.4f);  // room for the last tick label
  std::vector<double> values, lines;
  for (const im::GaugeSample& s : g) {
    if (std::isfinite(value(s))) values.push_back(value(s));
    if (std::isfinite(threshold(s))) lines.push_back(threshold(s));
  }
  double hi = 0.0;
  for (double v : values) hi = std::max(hi, v);
  for (double v : lines) hi = std::max(hi, v);
  hi = hi > 0.0 ? hi * 1.15 : 1.0;
  const plot::Range yr{0.0, hi};
  std::vector<double> yt = plot::NiceTicks(yr, 3);
  std::vector<std::string> yl;
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : hi;
  for (double t : yt) yl.push_back(plot::FormatTick(t, ystep));
  const int n = static_cast<int>(g.size());
  TimeAxis ax{p0.x, p1.x, n};
  // x ticks: steps before now (0 at the right)
  std::vector<double> xt;
  std::vector<std::string> xl;
  if (n > 1) {
    std::vector<double> ago = plot::NiceTicks(plot::Range{0.0, static_cast<double>(n - 1)}, 4);
    std::reverse(ago.begin(), ago.end());  // left to right: Axes skips a label that would overlap the previous one
    for (double t : ago) {
      xt.push_back(static_cast<double>(n - 1) - t);
      xl.push_back(t == 0.0 ? "0" : "−" + plot::FormatTick(t, 1.0));
    }
  }
  auto x_of = [&](double k) { return ax.X(static_cast<int>(std::lround(k))); };
  auto y_of = [&](double v) { return p1.y - static_cast<float>((v - yr.lo) / yr.Span()) * (p1.y - p0.y); };
  if (values.empty()) yt.clear(), yl.clear();  // no scale for a gauge the learner lacks
  Axes(dl, pal, p0, p1, xt, xl, yt, yl, x_of, y_of);
  dl->AddText(ImVec2(origin.x, p1.y + 5.0f), pal.caption, "steps");  // the x axis: steps before now
  if (values.empty()) {
    const char* none = "not for this learner";
    const ImVec2 ts = ImGui::CalcTextSize(none);
    dl->AddText(ImVec2((p0.x + p1.x - ts.x) * 0.5f, (p0.y + p1.y - ts.y) * 0.5f), pal.caption, none);
    return;
  }
  dl->PushClipRect(p0, p1, true);
  // the threshold (it may move as the learner refits): dashed, red
  std::vector<ImVec2> th, curve;
  for (int k = 0; k < n; ++k) {
    if (std::isfinite(threshold(g[k]))) th.emplace_back(ax.X(k), y_of(threshold(g[k])));
    if (std::isfinite(value(g[k]))) curve.emplace_back(ax.X(k), y_of(value(g[k])));
  }
  if (th.size() == 1) th.emplace_back(p0.x, th.front().y);
  DashedPolyline(dl, th, HelpColor(), 2.0f, 8.0f, 5.0f);
  if (curve.size() == 1) dl->AddCircleFilled(curve.front(), 3.0f, Neutral(pal));
  else dl->AddPolyline(curve.data(), static_cast<int>(curve.size()), Neutral(pal), 0, 2.0f);
  dl->PopClipRect();
}

// novelty and risk against their thresholds
void TimePlots(const im::LiveFrame& f, float width, float plot_h) {
  const Palette pal = CurrentPalette();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  ImVec2 o = ImGui::GetCursorScreenPos();
  TimePlot(dl, pal, "novelty (doubt)", "δ_h", f.gauges, [](const im::GaugeSample& s) { return s.novelty; },
           [](const im::GaugeSample& s) { return s.novelty_threshold; }, o, width, plot_h);
  ImGui::Dummy(ImVec2(width, plot_h));
  o = ImGui::GetCursorScreenPos();
  TimePlot(dl, pal, "risk 1 − Q(goal)", "1 − β_h", f.gauges, [](const im::GaugeSample& s) { return s.risk; },
           [](const im::GaugeSample& s) { return s.risk_threshold; }, o, width, plot_h);
  ImGui::Dummy(ImVec2(width, plot_h));
}

// the control strip, the interventions, the rate against α, the data set and the loss
void Counters(const im::LiveFrame& f, float width) {
  const float font = ImGui::GetFontSize();
  const Palette pal = CurrentPalette();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const std::vector<im::GaugeSample>& g = f.gauges;
  const float left = LeftMargin();
  // who was in control at each of the plotted steps
  ImVec2 o = ImGui::GetCursorScreenPos();
  float lx = o.x;
  for (im::Actor a : {im::Actor::kRobot, im::Actor::kExpert, im::Actor::kPerson}) {
    dl->AddRectFilled(ImVec2(lx, o.y + font * 0.2f), ImVec2(lx + font * 0.8f, o.y + font), ActorColor(a));
    lx += font * 1.1f;
    dl->AddText(ImVec2(lx, o.y), pal.text, ActorLabel(a));
    lx += ImGui::CalcTextSize(ActorLabel(a)).x + font * 0.8f;
  }
  // "in control" in the left margin, beside the strip (smaller: the margin is the tick labels')
  dl->AddText(ImGui::GetFont(), font * 0.75f, ImVec2(o.x, o.y + font * 1.35f), pal.text, "in");
  dl->AddText(ImGui::GetFont(), font * 0.75f, ImVec2(o.x, o.y + font * 1.95f), pal.text, "control");
  const ImVec2 s0(o.x + left, o.y + font * 1.3f), s1(o.x + width - font, o.y + font * 2.5f);
  dl->AddRectFilled(s0, s1, pal.plot_bg);
  const int n = static_cast<int>(g.size());
  const TimeAxis ax{s0.x, s1.x, n};
  for (int k = 0; k < n; ++k) {
    const float a = n <= 1 ? s0.x : ax.X(k), b = n <= 1 ? s1.x : (k + 1 < n ? ax.X(k + 1) : s1.x);
    dl->AddRectFilled(ImVec2(std::min(a, b - 1.0f), s0.y), ImVec2(b, s1.y), ActorColor(g[k].actor));
  }
  dl->AddRect(s0, s1, pal.border, 0.0f, 0, 1.5f);
  ImGui::Dummy(ImVec2(width, font * 2.9f));

  // interventions by cause: neutral bars, the count at each end
  o = ImGui::GetCursorScreenPos();
  dl->AddText(o, pal.text, "interventions by cause");
  const std::pair<const char*, int> causes[] = {{"novel", f.interventions_novel},
                                                {"risky", f.interventions_risky},
                                                {"person", f.interventions_person},
                                                {"other", f.interventions_other}};
  int most = 1;
  for (const auto& c : causes) most = std::max(most, c.second);
  float label_w = 0;
  for (const auto& c : causes) label_w = std::max(label_w, ImGui::CalcTextSize(c.first).x);
  // two causes a row: name, a neutral bar, the count
  const float cell = std::floor(width * 0.5f), num_w = ImGui::CalcTextSize("000").x + 6.0f;
  float y = o.y + font * 1.3f;
  for (size_t i = 0; i < 4; ++i) {
    const auto& [name, count] = causes[i];
    const float cx = o.x + cell * static_cast<float>(i % 2), cy = y + font * 1.15f * static_cast<float>(i / 2);
    dl->AddText(ImVec2(cx, cy), pal.text, name);
    const float bx0 = cx + label_w + 6.0f, bx1 = cx + cell - num_w - font * 0.5f;
    const float w = (bx1 - bx0) * static_cast<float>(count) / static_cast<float>(most);
    dl->AddRectFilled(ImVec2(bx0, cy + font * 0.15f), ImVec2(bx0 + std::max(w, 1.0f), cy + font * 0.95f), Bar(pal));
    const std::string num = std::to_string(count);
    dl->AddText(ImVec2(bx0 + w + 4.0f, cy), pal.text, num.c_str());
  }
  y += font * 2.3f;
  ImGui::Dummy(ImVec2(width, y - o.y + font * 0.3f));

  // the intervention rate against α: a bar over [0, max(2α, rate)], α marked
  o = ImGui::GetCursorScreenPos();
  const int steps = f.autonomous_steps + f.supervised_steps;
  const double rate = steps > 0 ? static_cast<double>(f.supervised_steps) / steps : 0.0;
  char line[160];
  if (f.target_rate > 0)
    std::snprintf(line, sizeof line, "intervention rate %.1f %% (α %.0f %%)", 100 * rate, 100 * f.target_rate);
  else
    std::snprintf(line, sizeof line, "intervention rate %.1f %% (no α)", 100 * rate);
  dl->AddText(o, pal.text, line);
  const float r0x = o.x + left, r1x = o.x + width - font, ry0 = o.y + font * 1.3f, ry1 = o.y + font * 2.2f;
  const double scale = std::max({2.0 * f.target_rate, rate * 1.1, 0.05});
  dl->AddRectFilled(ImVec2(r0x, ry0), ImVec2(r1x, ry1), pal.plot_bg);
  dl->AddRectFilled(ImVec2(r0x, ry0), ImVec2(r0x + (r1x - r0x) * static_cast<float>(std::min(1.0, rate / scale)), ry1), Bar(pal));
  dl->AddRect(ImVec2(r0x, ry0), ImVec2(r1x, ry1), pal.border, 0.0f, 0, 1.5f);
  dl->AddText(ImVec2(o.x, ry0 - font * 0.05f), pal.text, "rate");
  if (f.target_rate > 0) {
    const float ax_ = r0x + (r1x - r0x) * static_cast<float>(f.target_rate / scale);
    dl->AddLine(ImVec2(ax_, ry0 - 3.0f), ImVec2(ax_, ry1 + 3.0f), Neutral(pal), 3.0f);
    dl->AddText(ImVec2(ax_ - ImGui::CalcTextSize("α").x * 0.5f, ry1 + 2.0f), pal.text, "α");
  }
  ImGui::Dummy(ImVec2(width, font * 3.3f));

  // the data set and the policy's loss
  std::snprintf(line, sizeof line, "%s · data set %d · loss %.3g", engine::Count(steps, "step").c_str(), f.dataset_size, f.loss);
  ImGui::TextUnformatted(line);
}

}  // namespace

void ImitationGauges(const char* id, const im::LiveFrame& f, float width, float height) {
  ImGui::PushID(id);
  const float font = ImGui::GetFontSize();
  if (width >= font * 28.0f) {  // side by side: the time plots, then the counters
    const float half = std::floor((width - font) * 0.5f);
    ImGui::BeginGroup();
    TimePlots(f, half, std::max(font * 5.5f, height * 0.5f));
    ImGui::EndGroup();
    ImGui::SameLine(0.0f, font);
    ImGui::BeginGroup();
    Counters(f, half);
    ImGui::EndGroup();
  } else {
    TimePlots(f, width, font * 6.5f);
    Counters(f, width);
  }
  ImGui::PopID();
}

}  // namespace apprentice::gui
