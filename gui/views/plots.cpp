#include "gui/views/plots.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace apprentice::gui {

namespace {

constexpr ImU32 kPositive = IM_COL32(33, 102, 172, 255);
constexpr ImU32 kNegative = IM_COL32(178, 24, 43, 255);

double NiceStep(double range, int target_ticks) {
  const double raw = range / std::max(1, target_ticks);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / magnitude;
  return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * magnitude;
}

std::string ShortLabel(const std::string& name) {
  const auto colon = name.find(':');
  return colon == std::string::npos ? name : name.substr(colon + 1);
}

std::string FormatValue(double v) {
  char buf[32];
  if (!std::isfinite(v) || std::abs(v) >= 1e6)
    std::snprintf(buf, sizeof buf, "%.3g", v);  // 1e+308, not 309 digits
  else if (std::abs(v) >= 100 || v == std::round(v))
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else if (std::abs(v) >= 1)
    std::snprintf(buf, sizeof buf, "%.1f", v);
  else
    std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

}  // namespace

// Weights as drawn: finite and within ±kMaxDrawn. A scenario may hold any finite weight (±1e308):
// the axis range (hi − lo) would overflow to infinity and every bar coordinate become NaN or
// infinite (issue 19, crash 4). Labels still print the true value (FormatValue).
constexpr double kMaxDrawn = 1e150;
static double Drawable(double v) { return std::isfinite(v) ? std::clamp(v, -kMaxDrawn, kMaxDrawn) : 0.0; }

void WeightBars(const char* id, const std::vector<std::string>& labels, const Eigen::VectorXd& raw_values,
                const Eigen::VectorXd& raw_reference, float height, const char* values_name,
                const char* reference_name) {
  const Eigen::VectorXd values = raw_values.unaryExpr([](double v) { return Drawable(v); });
  const Eigen::VectorXd reference = raw_reference.unaryExpr([](double v) { return Drawable(v); });
  const int n = static_cast<int>(values.size());
  const bool has_ref = reference.size() == n && n > 0;
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float width = ImGui::GetContentRegionAvail().x;
  ImGui::PushID(id);
  ImGui::Dummy(ImVec2(width, height));
  const bool hovered = ImGui::IsItemHovered();
  ImGui::PopID();
  if (n == 0 || width < 50) return;

  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImU32 text = ImGui::GetColorU32(ImGuiCol_Text);
  const ImU32 faint = ImGui::GetColorU32(ImGuiCol_TextDisabled);
  const float font = ImGui::GetFontSize();
  if (static_cast<int>(labels.size()) < n) return;

  double lo = std::min(0.0, values.minCoeff()), hi = std::max(0.0, values.maxCoeff());
  if (has_ref) lo = std::min(lo, reference.minCoeff()), hi = std::max(hi, reference.maxCoeff());
  if (hi - lo < 1e-9) hi = lo + 1.0;
  const double step = NiceStep(hi - lo, 4);
  lo = std::floor(lo / step - 1e-9) * step;
  hi = std::ceil(hi / step + 1e-9) * step;

  // the margin fits the widest tick label ("-1e+150" for huge weights, "-0.00" usually)
  float widest_tick = ImGui::CalcTextSize("-0.00").x;
  for (int tick = 0; tick <= 64 && lo + tick * step <= hi + step * 0.5; ++tick) {
    const double v = lo + tick * step;
    widest_tick = std::max(widest_tick, ImGui::CalcTextSize(FormatValue(std::abs(v) < step * 1e-6 ? 0.0 : v).c_str()).x);
  }
  const float left = widest_tick + 10.0f;
  const float top = font * 1.5f, bottom = font * 1.5f;
  const ImVec2 p0(origin.x + left, origin.y + top);
  const ImVec2 p1(origin.x + width - 4.0f, origin.y + height - bottom);
  auto y_of = [&](double v) { return static_cast<float>(p1.y - (v - lo) / (hi - lo) * (p1.y - p0.y)); };

  dl->AddRectFilled(p0, p1, ImGui::GetColorU32(ImGuiCol_FrameBg));
  // y axis: ticks, labels and grid lines
  for (int tick = 0; tick <= 64; ++tick) {  // NiceStep gives about 4; bounded whatever the values
    const double v = lo + tick * step;
    if (!(v <= hi + step * 0.5)) break;
    const float y = y_of(v);
    dl->AddLine(ImVec2(p0.x, y), ImVec2(p1.x, y), faint & 0x60ffffff, 1.0f);
    const std::string s = FormatValue(std::abs(v) < step * 1e-6 ? 0.0 : v);
    const ImVec2 ts = ImGui::CalcTextSize(s.c_str());
    dl->AddText(ImVec2(p0.x - ts.x - 6.0f, y - ts.y * 0.5f), text, s.c_str());
  }
  const float zero = y_of(0.0);
  dl->AddLine(ImVec2(p0.x, zero), ImVec2(p1.x, zero), text, 2.0f);

  const float group = (p1.x - p0.x) / n;
  const float bar = has_ref ? group * 0.38f : group * 0.7f;
  // x labels: names when they fit, else every k-th index
  float widest = 0;
  for (int i = 0; i < n; ++i) widest = std::max(widest, ImGui::CalcTextSize(ShortLabel(labels[i]).c_str()).x);
  const bool names_fit = widest + 6 <= group;
  int every = 1;
  if (!names_fit) every = std::max(1, static_cast<int>(std::ceil((ImGui::CalcTextSize("00").x + 12) / group)));
  if (every > 1) every = every <= 2 ? 2 : every <= 4 ? 4 : every <= 8 ? 8 : 16;
  for (int i = 0; i < n; ++i) {
    const float gx = p0.x + group * i;
    const float cx = gx + group * 0.5f;
    const float x_value = has_ref ? cx - bar - 1.0f : cx - bar * 0.5f;
    const double v = values[i];
    const float y = y_of(v);
    dl->AddRectFilled(ImVec2(x_value, std::min(y, zero)), ImVec2(x_value + bar, std::max(y, zero) + (v == 0 ? 1.0f : 0.0f)),
                      v >= 0 ? kPositive : kNegative);
    if (has_ref) {
      const double r = reference[i];
      const float yr = y_of(r);
      const ImVec2 a(cx + 1.0f, std::min(yr, zero)), b(cx + 1.0f + bar, std::max(yr, zero) + (r == 0 ? 1.0f : 0.0f));
      dl->AddRectFilled(a, b, IM_COL32(200, 200, 200, 255));
      dl->AddRect(a, b, text, 0.0f, 0, 2.0f);  // the text colour: visible in both themes
    }
    if (group >= 56) {
      const std::string s = FormatValue(raw_values[i]);
      const ImVec2 ts = ImGui::CalcTextSize(s.c_str());
      const float ly = v >= 0 ? y - ts.y - 1 : y + 1;
      dl->AddText(ImVec2(x_value + bar * 0.5f - ts.x * 0.5f, std::clamp(ly, p0.y, p1.y - ts.y)), text, s.c_str());
    }
    if (i % every == 0) {
      const std::string s = names_fit ? ShortLabel(labels[i]) : std::to_string(i);
      const ImVec2 ts = ImGui::CalcTextSize(s.c_str());
      dl->AddText(ImVec2(cx - ts.x * 0.5f, p1.y + 3.0f), text, s.c_str());
    }
  }
  // legend
  float lx = p0.x;
  const float ly = origin.y + 2.0f;
  dl->AddRectFilled(ImVec2(lx, ly + 3), ImVec2(lx + font * 0.8f, ly + 3 + font * 0.8f), kPositive);
  dl->AddRectFilled(ImVec2(lx + font * 0.4f, ly + 3), ImVec2(lx + font * 0.8f, ly + 3 + font * 0.8f), kNegative);
  lx += font * 0.8f + 6;
  dl->AddText(ImVec2(lx, ly), text, values_name);
  lx += ImGui::CalcTextSize(values_name).x + font;
  if (has_ref) {
    dl->AddRectFilled(ImVec2(lx, ly + 3), ImVec2(lx + font * 0.8f, ly + 3 + font * 0.8f), IM_COL32(200, 200, 200, 255));
    dl->AddRect(ImVec2(lx, ly + 3), ImVec2(lx + font * 0.8f, ly + 3 + font * 0.8f), text, 0, 0, 2.0f);
    lx += font * 0.8f + 6;
    dl->AddText(ImVec2(lx, ly), text, reference_name);
  }
  if (!names_fit) {
    const char* note = "x: feature index";
    dl->AddText(ImVec2(p1.x - ImGui::CalcTextSize(note).x, ly), faint, note);
  }
  if (hovered) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    const int i = static_cast<int>((m.x - p0.x) / group);
    if (i >= 0 && i < n && m.x >= p0.x) {
      if (has_ref)
        ImGui::SetTooltip("%s\n%s: %.3f\n%s: %.3f", labels[i].c_str(), values_name, values[i], reference_name, reference[i]);
      else
        ImGui::SetTooltip("%s\n%s: %.3f", labels[i].c_str(), values_name, values[i]);
    }
  }
}

}  // namespace apprentice::gui
