#pragma once
// What the learning plots (feature_space_plot.cpp, convergence_plot.cpp) share: the palette, canvas
// text with a little markup, and drawing helpers (stars, dashed lines, axes). ImGui only; internal
// to gui/views/.

#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/palette.h"
#include "gui/views/learning_plots.h"
#include "gui/views/plot_math.h"

namespace apprentice::gui::plot_canvas {


// ---- colours that read on a projector in both themes (Okabe–Ito hues, lighter when dark) ----

// The roles' colours come from engine/palette.h (one meaning per colour across the workbench);
// here only the theme's own (text, grid, background).
struct Palette {
  bool dark = false;
  ImU32 text, caption, plot_bg, grid, border;
  ImU32 expert, mu, trail, hull_fill, hull_line, margin, person, robot, danger;
  ImU32 series[6];
};

inline Palette CurrentPalette() {
  const ImVec4 wb = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
  Palette p;
  p.dark = 0.299f * wb.x + 0.587f * wb.y + 0.114f * wb.z < 0.5f;
  p.text = ImGui::GetColorU32(ImGuiCol_Text);
  p.caption = p.dark ? IM_COL32(175, 175, 180, 255) : IM_COL32(80, 80, 85, 255);  // quieter, still readable
  p.plot_bg = p.dark ? IM_COL32(24, 24, 28, 255) : IM_COL32(255, 255, 255, 255);
  p.grid = p.dark ? IM_COL32(68, 68, 76, 255) : IM_COL32(222, 222, 222, 255);
  p.border = p.dark ? IM_COL32(120, 120, 130, 255) : IM_COL32(140, 140, 140, 255);
  const engine::palette::PlotRoles r = engine::palette::PlotRolesFor(p.dark);
  p.expert = r.demonstration;
  p.mu = r.learner;
  p.trail = r.trail;
  p.hull_fill = r.mixture_fill;
  p.hull_line = r.mixture;
  p.margin = r.margin;
  p.person = r.person;
  p.robot = r.robot;
  p.danger = r.danger;
  std::copy(r.compare, r.compare + 6, p.series);
  return p;
}


inline ImU32 WithAlpha(ImU32 c, int alpha) { return (c & ~IM_COL32_A_MASK) | (static_cast<ImU32>(alpha) << IM_COL32_A_SHIFT); }

// ---- canvas text with a little markup ----
// "_X" or "_{XY}" is a subscript and a combining macron (U+0304) draws a bar over the glyph before
// it (μ̄): the UI font atlas holds neither subscripts nor combining marks.

inline int Utf8Length(unsigned char lead) { return lead < 0x80 ? 1 : lead >> 5 == 6 ? 2 : lead >> 4 == 14 ? 3 : 4; }

// draws `s` at `pos` when `dl` is given; returns its width
inline float RichText(ImDrawList* dl, ImVec2 pos, ImU32 col, const std::string& s, float size_px = 0.0f) {
  ImFont* font = ImGui::GetFont();
  const float size = size_px > 0.0f ? size_px : ImGui::GetFontSize(), sub = std::round(size * 0.72f);
  float x = pos.x, glyph_x0 = x, glyph_x1 = x;
  size_t i = 0;
  while (i < s.size()) {
    if (s[i] == '\\' && i + 1 < s.size()) ++i;  // an escaped character stands for itself
    else if (s[i] == '_' && i + 1 < s.size()) {
      size_t begin = i + 1, end;
      if (s[begin] == '{') {
        end = s.find('}', begin);
        if (end == std::string::npos) end = s.size();
        i = std::min(s.size(), end + 1);
        ++begin;
      } else {
        end = begin + static_cast<size_t>(Utf8Length(static_cast<unsigned char>(s[begin])));
        i = end;
      }
      const char* a = s.data() + begin;
      const char* b = s.data() + std::min(end, s.size());
      if (dl) dl->AddText(font, sub, ImVec2(x, pos.y + std::round(size * 0.36f)), col, a, b);
      x += font->CalcTextSizeA(sub, FLT_MAX, 0.0f, a, b).x;
      continue;
    }
    if (s.compare(i, 2, "\xCC\x84") == 0) {
      if (dl)
        dl->AddLine(ImVec2(glyph_x0 + 1.0f, pos.y + std::round(size * 0.2f)),
                    ImVec2(glyph_x1 - 0.5f, pos.y + std::round(size * 0.2f)), col, std::max(1.0f, size / 14.0f));
      i += 2;
      continue;
    }
    const size_t n = std::min(s.size() - i, static_cast<size_t>(Utf8Length(static_cast<unsigned char>(s[i]))));
    const char* a = s.data() + i;
    const float w = font->CalcTextSizeA(size, FLT_MAX, 0.0f, a, a + n).x;
    if (dl) dl->AddText(font, size, ImVec2(x, pos.y), col, a, a + n);
    glyph_x0 = x, glyph_x1 = x + w;
    x += w;
    i += n;
  }
  return x - pos.x;
}

inline float RichWidth(const std::string& s) { return RichText(nullptr, ImVec2(0, 0), 0, s); }


// data (feature names, run labels, objective names) inside a RichText label: '_' and '\\' literal
inline std::string Escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '_' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

inline std::string ShortLabel(const std::string& name) {
  const auto colon = name.find(':');
  return colon == std::string::npos ? name : name.substr(colon + 1);
}

inline std::string Format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// a distance label: 3 significant digits
inline std::string FormatLength(double v) { return Format(std::abs(v) >= 1e-3 || v == 0.0 ? "%.3g" : "%.2e", v); }

// a vector for a tooltip: named lines when short, else rows of 8 numbers
inline std::string VectorText(const char* what, const Eigen::VectorXd& v, const std::vector<std::string>& names) {
  if (v.size() == 0) return std::string(what) + ": none\n";
  std::string out;
  char buf[96];
  if (v.size() <= 12) {
    out = std::string(what) + ":\n";
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      const std::string name = i < static_cast<Eigen::Index>(names.size()) ? ShortLabel(names[i]) : std::to_string(i);
      std::snprintf(buf, sizeof buf, "  %s  %.5g\n", name.c_str(), v[i]);
      out += buf;
    }
    return out;
  }
  std::snprintf(buf, sizeof buf, "%s (%d values, 8 a row):\n", what, static_cast<int>(v.size()));
  out = buf;
  for (Eigen::Index i = 0; i < v.size(); i += 8) {
    std::snprintf(buf, sizeof buf, "  %2d:", static_cast<int>(i));
    out += buf;
    for (Eigen::Index j = i; j < std::min<Eigen::Index>(v.size(), i + 8); ++j) {
      std::snprintf(buf, sizeof buf, " %.4f", v[j]);
      out += buf;
    }
    out += '\n';
  }
  return out;
}

// ---- drawing helpers ----

struct Box {
  float x0, y0, x1, y1;
  bool Overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  bool Inside(const Box& o) const { return x0 >= o.x0 && y0 >= o.y0 && x1 <= o.x1 && y1 <= o.y1; }
};

// a five-pointed star (not convex: a fan of triangles), outlined
inline void Star(ImDrawList* dl, ImVec2 c, float r, ImU32 fill, ImU32 outline) {
  ImVec2 pts[10];
  for (int i = 0; i < 10; ++i) {
    const float a = -1.5707963f + static_cast<float>(i) * 0.6283185f;
    const float rr = i % 2 == 0 ? r : r * 0.42f;
    pts[i] = ImVec2(c.x + rr * std::cos(a), c.y + rr * std::sin(a));
  }
  for (int i = 0; i < 10; ++i) dl->AddTriangleFilled(c, pts[i], pts[(i + 1) % 10], fill);
  dl->AddPolyline(pts, 10, outline, ImDrawFlags_Closed, 1.5f);
}

// a polyline with dashes of `dash` px and gaps of `gap` px (dotted: short dashes)
inline void DashedPolyline(ImDrawList* dl, const std::vector<ImVec2>& pts, ImU32 col, float thickness, float dash, float gap) {
  float phase = 0.0f;  // distance into the current dash+gap period
  const float period = dash + gap;
  for (size_t i = 1; i < pts.size(); ++i) {
    const ImVec2 a = pts[i - 1], b = pts[i];
    const float len = std::hypot(b.x - a.x, b.y - a.y);
    if (len <= 0.0f) continue;
    const ImVec2 u((b.x - a.x) / len, (b.y - a.y) / len);
    float t = 0.0f;
    while (t < len) {
      const float in_period = std::fmod(phase, period);
      const float step = in_period < dash ? std::min(dash - in_period, len - t) : std::min(period - in_period, len - t);
      if (in_period < dash)
        dl->AddLine(ImVec2(a.x + u.x * t, a.y + u.y * t), ImVec2(a.x + u.x * (t + step), a.y + u.y * (t + step)), col,
                    thickness);
      t += step;
      phase += step;
    }
  }
}

enum class LineStyle { kSolid, kDashed, kDotted };

inline void StyledPolyline(ImDrawList* dl, const std::vector<ImVec2>& pts, ImU32 col, LineStyle style) {
  if (pts.size() < 2) return;
  if (style == LineStyle::kSolid)
    dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), col, 0, 2.5f);
  else if (style == LineStyle::kDashed)
    DashedPolyline(dl, pts, col, 2.0f, 9.0f, 5.0f);
  else
    DashedPolyline(dl, pts, col, 2.5f, 2.5f, 4.0f);
}

// draws legend entries left to right, wrapping at `right`; returns the height used
struct Legend {
  ImDrawList* dl;
  float left, right, y, x, line_h;
  bool draw;
  // `swatch` draws a symbol into [x, x + w] × the line; returns nothing
  template <typename Swatch>
  void Item(float swatch_w, const std::string& label, ImU32 text, Swatch swatch) {
    const float w = swatch_w + 6.0f + RichWidth(label);
    if (x > left && x + w > right) x = left, y += line_h;
    if (draw) {
      swatch(ImVec2(x, y), ImVec2(x + swatch_w, y + line_h));
      RichText(dl, ImVec2(x + swatch_w + 6.0f, y), text, label);
    }
    x += w + line_h * 0.9f;
  }
};

// an option-row helper: the next widget on the same line when `width` still fits
inline void SameLineIfFits(float width) {
  const float right = ImGui::GetItemRectMax().x + ImGui::GetStyle().ItemSpacing.x;
  const float limit = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
  if (right + width <= limit) ImGui::SameLine();
}

inline float CheckboxWidth(const char* label) {
  return ImGui::GetFrameHeight() + ImGui::GetStyle().ItemInnerSpacing.x + ImGui::CalcTextSize(label).x;
}

inline bool FeatureCombo(const char* id, const std::vector<std::string>& names, int* index, float width) {
  bool changed = false;
  ImGui::SetNextItemWidth(width);
  const std::string preview = *index >= 0 && *index < static_cast<int>(names.size()) ? ShortLabel(names[*index]) : "";
  if (ImGui::BeginCombo(id, preview.c_str())) {
    for (int i = 0; i < static_cast<int>(names.size()); ++i) {
      const bool is_selected = i == *index;
      if (ImGui::Selectable(ShortLabel(names[i]).c_str(), is_selected)) *index = i, changed = true;
      if (is_selected) ImGui::SetItemDefaultFocus();
    }
    ImGui::EndCombo();
  }
  return changed;
}

// the plot rectangle's frame, grid and tick labels; `x_of` / `y_of` map data to pixels
template <typename XOf, typename YOf>
inline void Axes(ImDrawList* dl, const Palette& pal, ImVec2 p0, ImVec2 p1, const std::vector<double>& xt,
          const std::vector<std::string>& xl, const std::vector<double>& yt, const std::vector<std::string>& yl,
          XOf x_of, YOf y_of) {
  dl->AddRectFilled(p0, p1, pal.plot_bg);
  for (size_t i = 0; i < yt.size(); ++i) {
    const float y = y_of(yt[i]);
    dl->AddLine(ImVec2(p0.x, y), ImVec2(p1.x, y), pal.grid, 1.0f);
    const ImVec2 ts = ImGui::CalcTextSize(yl[i].c_str());
    dl->AddText(ImVec2(p0.x - ts.x - 7.0f, y - ts.y * 0.5f), pal.text, yl[i].c_str());
    dl->AddLine(ImVec2(p0.x - 4.0f, y), ImVec2(p0.x, y), pal.border, 1.5f);
  }
  float last_right = -FLT_MAX;
  for (size_t i = 0; i < xt.size(); ++i) {
    const float x = x_of(xt[i]);
    dl->AddLine(ImVec2(x, p0.y), ImVec2(x, p1.y), pal.grid, 1.0f);
    dl->AddLine(ImVec2(x, p1.y), ImVec2(x, p1.y + 4.0f), pal.border, 1.5f);
    const ImVec2 ts = ImGui::CalcTextSize(xl[i].c_str());
    const float left = x - ts.x * 0.5f;
    if (left < last_right + 8.0f) continue;  // never overlap: skip a crowded label
    dl->AddText(ImVec2(left, p1.y + 5.0f), pal.text, xl[i].c_str());
    last_right = left + ts.x;
  }
  dl->AddRect(p0, p1, pal.border, 0.0f, 0, 1.5f);
}


}  // namespace apprentice::gui::plot_canvas
