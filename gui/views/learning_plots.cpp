#include "gui/views/learning_plots.h"

#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <string>

#include "gui/views/plot_math.h"

namespace apprentice::gui {

namespace {

// ---- colours that read on a projector in both themes (Okabe–Ito hues, lighter when dark) ----

struct Palette {
  bool dark = false;
  ImU32 text, caption, plot_bg, grid, border;
  ImU32 expert, mu, trail, hull_fill, hull_line, margin;
  ImU32 series[6];
};

Palette CurrentPalette() {
  const ImVec4 wb = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
  Palette p;
  p.dark = 0.299f * wb.x + 0.587f * wb.y + 0.114f * wb.z < 0.5f;
  p.text = ImGui::GetColorU32(ImGuiCol_Text);
  p.caption = p.dark ? IM_COL32(175, 175, 180, 255) : IM_COL32(80, 80, 85, 255);  // quieter, still readable
  if (p.dark) {
    p.plot_bg = IM_COL32(24, 24, 28, 255);
    p.grid = IM_COL32(68, 68, 76, 255);
    p.border = IM_COL32(120, 120, 130, 255);
    p.expert = IM_COL32(245, 185, 30, 255);
    p.mu = IM_COL32(90, 180, 240, 255);
    p.trail = IM_COL32(245, 125, 50, 255);
    p.hull_fill = IM_COL32(0, 200, 150, 44);
    p.hull_line = IM_COL32(0, 200, 150, 255);
    p.margin = IM_COL32(240, 110, 200, 255);
    const ImU32 s[6] = {IM_COL32(90, 180, 240, 255), IM_COL32(245, 125, 50, 255), IM_COL32(0, 200, 150, 255),
                        IM_COL32(240, 110, 200, 255), IM_COL32(245, 185, 30, 255), IM_COL32(200, 200, 200, 255)};
    std::copy(s, s + 6, p.series);
  } else {
    p.plot_bg = IM_COL32(255, 255, 255, 255);
    p.grid = IM_COL32(222, 222, 222, 255);
    p.border = IM_COL32(140, 140, 140, 255);
    p.expert = IM_COL32(235, 160, 0, 255);
    p.mu = IM_COL32(0, 100, 180, 255);
    p.trail = IM_COL32(210, 80, 0, 255);
    p.hull_fill = IM_COL32(0, 158, 115, 40);
    p.hull_line = IM_COL32(0, 140, 100, 255);
    p.margin = IM_COL32(180, 30, 120, 255);
    const ImU32 s[6] = {IM_COL32(0, 100, 180, 255), IM_COL32(210, 80, 0, 255), IM_COL32(0, 140, 100, 255),
                        IM_COL32(180, 30, 120, 255), IM_COL32(170, 120, 0, 255), IM_COL32(90, 90, 90, 255)};
    std::copy(s, s + 6, p.series);
  }
  return p;
}

}  // namespace

unsigned int SeriesColor(int index) { return CurrentPalette().series[((index % 6) + 6) % 6]; }

namespace {

ImU32 WithAlpha(ImU32 c, int alpha) { return (c & ~IM_COL32_A_MASK) | (static_cast<ImU32>(alpha) << IM_COL32_A_SHIFT); }

// ---- canvas text with a little markup ----
// "_X" or "_{XY}" is a subscript and a combining macron (U+0304) draws a bar over the glyph before
// it (μ̄): the UI font atlas holds neither subscripts nor combining marks.

int Utf8Length(unsigned char lead) { return lead < 0x80 ? 1 : lead >> 5 == 6 ? 2 : lead >> 4 == 14 ? 3 : 4; }

// draws `s` at `pos` when `dl` is given; returns its width
float RichText(ImDrawList* dl, ImVec2 pos, ImU32 col, const std::string& s, float size_px = 0.0f) {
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

float RichWidth(const std::string& s) { return RichText(nullptr, ImVec2(0, 0), 0, s); }

}  // namespace

float PlotText(ImDrawList* dl, ImVec2 pos, unsigned int color, const std::string& text, float size) {
  return RichText(dl, pos, color, text, size);
}

namespace {

// data (feature names, run labels, objective names) inside a RichText label: '_' and '\\' literal
std::string Escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '_' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

std::string ShortLabel(const std::string& name) {
  const auto colon = name.find(':');
  return colon == std::string::npos ? name : name.substr(colon + 1);
}

std::string Format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// a distance label: 3 significant digits
std::string FormatLength(double v) { return Format(std::abs(v) >= 1e-3 || v == 0.0 ? "%.3g" : "%.2e", v); }

// a vector for a tooltip: named lines when short, else rows of 8 numbers
std::string VectorText(const char* what, const Eigen::VectorXd& v, const std::vector<std::string>& names) {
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
void Star(ImDrawList* dl, ImVec2 c, float r, ImU32 fill, ImU32 outline) {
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
void DashedPolyline(ImDrawList* dl, const std::vector<ImVec2>& pts, ImU32 col, float thickness, float dash, float gap) {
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

void StyledPolyline(ImDrawList* dl, const std::vector<ImVec2>& pts, ImU32 col, LineStyle style) {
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
void SameLineIfFits(float width) {
  const float right = ImGui::GetItemRectMax().x + ImGui::GetStyle().ItemSpacing.x;
  const float limit = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
  if (right + width <= limit) ImGui::SameLine();
}

float CheckboxWidth(const char* label) {
  return ImGui::GetFrameHeight() + ImGui::GetStyle().ItemInnerSpacing.x + ImGui::CalcTextSize(label).x;
}

bool FeatureCombo(const char* id, const std::vector<std::string>& names, int* index, float width) {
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
void Axes(ImDrawList* dl, const Palette& pal, ImVec2 p0, ImVec2 p1, const std::vector<double>& xt,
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

}  // namespace

// ============================== feature space ==============================

void FeatureSpacePlot(const char* id, const std::vector<std::string>& feature_names,
                      const Eigen::VectorXd& mu_expert, const RecordList& history, int selected,
                      FeatureSpaceOptions& options, float height) {
  namespace pm = plot;
  const int k = static_cast<int>(mu_expert.size());
  const float font = ImGui::GetFontSize();
  ImGui::PushID(id);
  const float top = ImGui::GetCursorScreenPos().y;

  // option row: PCA, the two features, the layers
  std::vector<std::string> names = feature_names;
  for (int i = static_cast<int>(names.size()); i < k; ++i) names.push_back("feature " + std::to_string(i));
  if (k >= 2) {
    options.feature_x = std::clamp(options.feature_x, 0, k - 1);
    options.feature_y = std::clamp(options.feature_y, 0, k - 1);
  }
  ImGui::Checkbox("PCA", &options.pca);
  const float combo_w = font * 7.0f;
  ImGui::BeginDisabled(options.pca || k < 2);
  SameLineIfFits(ImGui::CalcTextSize("x").x + combo_w + ImGui::GetStyle().ItemInnerSpacing.x);
  ImGui::TextUnformatted("x");
  ImGui::SameLine(0.0f, ImGui::GetStyle().ItemInnerSpacing.x);
  FeatureCombo("##feature_x", names, &options.feature_x, combo_w);
  SameLineIfFits(ImGui::CalcTextSize("y").x + combo_w + ImGui::GetStyle().ItemInnerSpacing.x);
  ImGui::TextUnformatted("y");
  ImGui::SameLine(0.0f, ImGui::GetStyle().ItemInnerSpacing.x);
  FeatureCombo("##feature_y", names, &options.feature_y, combo_w);
  ImGui::EndDisabled();
  SameLineIfFits(CheckboxWidth("hull"));
  ImGui::Checkbox("hull", &options.hull);
  SameLineIfFits(CheckboxWidth("trail"));
  ImGui::Checkbox("trail", &options.trail);
  SameLineIfFits(CheckboxWidth("margin"));
  ImGui::Checkbox("margin", &options.margin);

  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float width = ImGui::GetContentRegionAvail().x;
  const float canvas_h = std::max(height - (origin.y - top), font * 12.0f);
  ImGui::Dummy(ImVec2(width, canvas_h));
  const bool hovered = ImGui::IsItemHovered();
  ImGui::PopID();
  if (width < 120.0f) return;

  ImDrawList* dl = ImGui::GetWindowDrawList();
  const Palette pal = CurrentPalette();
  if (k == 0) {
    dl->AddText(ImVec2(origin.x + 4, origin.y + 4), pal.caption, "feature space: no features");
    return;
  }
  const bool pca = options.pca || k < 2;
  const int fx = k >= 2 ? options.feature_x : 0, fy = k >= 2 ? options.feature_y : 0;

  // the records shown (a timeline replays the picture) and every μ of the run (fixes the view)
  const int n_all = static_cast<int>(history.size());
  const int last = selected < 0 ? n_all - 1 : std::min(selected, n_all - 1);
  const auto usable = [&](const Eigen::VectorXd& v) { return v.size() == k && v.allFinite(); };
  std::vector<Eigen::VectorXd> fit_points{mu_expert};
  for (const auto& r : history)
    if (r && usable(r->mu)) fit_points.push_back(r->mu);
  pm::Pca2 pca_fit;
  if (pca) pca_fit = pm::FitPca2(fit_points, mu_expert);
  const auto project = [&](const Eigen::VectorXd& v) -> Eigen::Vector2d {
    if (pca) return pca_fit.Project(v);
    return Eigen::Vector2d(v[fx], v[fy]);
  };

  // the margin's foot: the record's μ̄ (Abbeel & Ng), else the nearest point of conv{μ_0..μ_i}
  // (Wolfe's min-norm point of {μ_E − μ_j}, in full dimension)
  bool has_foot = false, foot_is_mu_bar = false;
  Eigen::VectorXd foot;
  if (last >= 0 && history[last]) {
    if (usable(history[last]->mu_bar)) {
      foot = history[last]->mu_bar, has_foot = true, foot_is_mu_bar = true;
    } else {
      std::vector<Eigen::VectorXd> mus;
      for (int i = 0; i <= last; ++i)
        if (history[i] && usable(history[i]->mu)) mus.push_back(history[i]->mu);
      if (auto nearest = pm::NearestHullPoint(mus, mu_expert); nearest.ok()) foot = *nearest, has_foot = true;
    }
  }
  const bool draw_margin = options.margin && has_foot;
  const bool any_trail = std::any_of(history.begin(), history.begin() + (last + 1),
                                     [&](const auto& r) { return r && usable(r->mu_bar); });

  // layout: legend, y label, plot, x ticks, x label, caption
  const float line = font * 1.25f;
  Legend legend{dl, origin.x + 4.0f, origin.x + width - 4.0f, origin.y + 2.0f, origin.x + 4.0f, line, false};
  const auto legend_items = [&](Legend& L) {
    L.Item(font, "μ_E expert", pal.text, [&](ImVec2 a, ImVec2 b) {
      Star(dl, ImVec2((a.x + b.x) * 0.5f, (a.y + b.y) * 0.5f), font * 0.5f, pal.expert, pal.text);
    });
    L.Item(font, "μ_i learner", pal.text, [&](ImVec2 a, ImVec2 b) {
      dl->AddCircleFilled(ImVec2((a.x + b.x) * 0.5f, (a.y + b.y) * 0.5f), 5.0f, pal.mu);
    });
    if (options.trail && any_trail)
      L.Item(font * 1.4f, "μ\xCC\x84 trail", pal.text, [&](ImVec2 a, ImVec2 b) {
        const float cy = (a.y + b.y) * 0.5f;
        dl->AddLine(ImVec2(a.x, cy), ImVec2(b.x, cy), pal.trail, 2.0f);
        dl->AddRectFilled(ImVec2(b.x - 4.0f - font * 0.35f, cy - 3.5f), ImVec2(b.x - font * 0.35f + 3.0f, cy + 3.5f), pal.trail);
      });
    if (options.hull)
      L.Item(font, "hull", pal.text, [&](ImVec2 a, ImVec2 b) {
        dl->AddRectFilled(ImVec2(a.x, a.y + 3), ImVec2(b.x, b.y - 3), pal.hull_fill);
        dl->AddRect(ImVec2(a.x, a.y + 3), ImVec2(b.x, b.y - 3), pal.hull_line, 0, 0, 1.5f);
      });
  };
  legend_items(legend);
  const float legend_h = legend.y + line - origin.y;
  legend = Legend{dl, origin.x + 4.0f, origin.x + width - 4.0f, origin.y + 2.0f, origin.x + 4.0f, line, true};

  char xlabel[160], ylabel[160];
  if (pca) {
    const Eigen::Vector2d e = pca_fit.Explained() * 100.0;
    std::snprintf(xlabel, sizeof xlabel, "PC1 (%.0f %% var)", e[0]);
    std::snprintf(ylabel, sizeof ylabel, "PC2 (%.0f %% var)", e[1]);
  } else {
    std::snprintf(xlabel, sizeof xlabel, "μ %s", Escaped(ShortLabel(names[fx])).c_str());
    std::snprintf(ylabel, sizeof ylabel, "μ %s", Escaped(ShortLabel(names[fy])).c_str());
  }

  // data range over the whole run (scrubbing the timeline keeps the view), equal aspect
  std::vector<double> xs, ys;
  const auto add_range = [&](const Eigen::VectorXd& v) {
    const Eigen::Vector2d p = project(v);
    xs.push_back(p.x()), ys.push_back(p.y());
  };
  add_range(mu_expert);
  for (const auto& r : history) {
    if (!r) continue;
    if (usable(r->mu)) add_range(r->mu);
    if (usable(r->mu_bar)) add_range(r->mu_bar);
  }
  pm::Range xr = pm::DataRange(xs), yr = pm::DataRange(ys);
  const double spread = std::max({xr.Span(), yr.Span(), 1e-3});
  xr = pm::Padded(xr, 0.08, spread * 0.5), yr = pm::Padded(yr, 0.08, spread * 0.5);

  // y tick labels decide the left margin; computed twice (the aspect fit changes the range)
  const float top_y = origin.y + legend_h + line;  // the y label sits above the plot
  const float bottom = line * 3.1f;                // x ticks, x label, caption
  const float plot_h = std::max(40.0f, canvas_h - (top_y - origin.y) - bottom);
  std::vector<double> yt;
  std::vector<std::string> yl;
  float left = 0.0f;
  for (int pass = 0; pass < 2; ++pass) {
    pm::Range y2 = yr, x2 = xr;
    pm::EqualAspect(x2, y2, width - left - 12.0f, plot_h);
    yt = pm::NiceTicks(y2, std::max(2, static_cast<int>(plot_h / (font * 2.6f))));
    const double ystep = yt.size() > 1 ? yt[1] - yt[0] : y2.Span();
    yl.clear();
    float widest = 0.0f;
    for (double v : yt) {
      yl.push_back(pm::FormatTick(v, ystep));
      widest = std::max(widest, ImGui::CalcTextSize(yl.back().c_str()).x);
    }
    left = widest + 12.0f;
  }
  const ImVec2 p0(origin.x + left, top_y), p1(origin.x + width - 12.0f, top_y + plot_h);
  pm::EqualAspect(xr, yr, p1.x - p0.x, p1.y - p0.y);
  yt = pm::NiceTicks(yr, std::max(2, static_cast<int>(plot_h / (font * 2.6f))));
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : yr.Span();
  yl.clear();
  for (double v : yt) yl.push_back(pm::FormatTick(v, ystep));
  const float xlabel_w = ImGui::CalcTextSize("-0.000").x + 16.0f;
  const std::vector<double> xt = pm::NiceTicks(xr, std::max(2, static_cast<int>((p1.x - p0.x) / (xlabel_w * 1.6f))));
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : xr.Span();
  std::vector<std::string> xl;
  for (double v : xt) xl.push_back(pm::FormatTick(v, xstep));
  const auto x_of = [&](double v) { return static_cast<float>(p0.x + (v - xr.lo) / xr.Span() * (p1.x - p0.x)); };
  const auto y_of = [&](double v) { return static_cast<float>(p1.y - (v - yr.lo) / yr.Span() * (p1.y - p0.y)); };
  const auto screen = [&](const Eigen::VectorXd& v) {
    const Eigen::Vector2d p = project(v);
    return ImVec2(x_of(p.x()), y_of(p.y()));
  };

  legend_items(legend);
  Axes(dl, pal, p0, p1, xt, xl, yt, yl, x_of, y_of);
  RichText(dl, ImVec2(origin.x + 4.0f, top_y - line), pal.text, ylabel);
  const float xw = RichWidth(xlabel);
  RichText(dl, ImVec2((p0.x + p1.x - xw) * 0.5f, p1.y + line * 1.05f), pal.text, xlabel);

  // caption: what is projected and which lengths are true
  {
    const std::string of = pca ? "2-D PCA of μ_E and all μ_i" : "features " + std::to_string(fx) + ", " +
                                                                   std::to_string(fy) + " of " + std::to_string(k);
    const std::string caption = of + "; hull = projection of conv{μ_i}; lengths in full " + std::to_string(k) + "-D";
    const std::string shorter = of + "; lengths in " + std::to_string(k) + "-D";
    const std::string& c = RichWidth(caption) <= width - 8.0f ? caption : shorter;
    RichText(dl, ImVec2(origin.x + 4.0f, p1.y + line * 2.1f), pal.caption, c);
  }

  dl->PushClipRect(p0, p1, true);
  // the hull of the shown μ_i (2-D hull of the projected points = projection of the k-D hull)
  std::vector<int> shown;  // record indices with a μ, up to `last`
  for (int i = 0; i <= last; ++i)
    if (history[i] && usable(history[i]->mu)) shown.push_back(i);
  if (options.hull && shown.size() >= 2) {
    std::vector<Eigen::Vector2d> pts;
    for (int i : shown) pts.push_back(project(history[i]->mu));
    const std::vector<int> hull = pm::ConvexHull(pts);
    std::vector<ImVec2> poly;
    for (int h : hull) poly.push_back(ImVec2(x_of(pts[h].x()), y_of(pts[h].y())));
    if (poly.size() >= 3) {
      // counter-clockwise with y up is clockwise on screen, as ImGui's filler wants
      dl->AddConvexPolyFilled(poly.data(), static_cast<int>(poly.size()), pal.hull_fill);
      dl->AddPolyline(poly.data(), static_cast<int>(poly.size()), pal.hull_line, ImDrawFlags_Closed, 1.5f);
    } else if (poly.size() == 2) {
      dl->AddLine(poly[0], poly[1], pal.hull_line, 1.5f);
    }
  }
  // the μ̄ trail
  std::vector<std::pair<int, ImVec2>> trail;
  if (options.trail)
    for (int i = 0; i <= last; ++i)
      if (history[i] && usable(history[i]->mu_bar)) trail.emplace_back(i, screen(history[i]->mu_bar));
  if (trail.size() >= 2) {
    std::vector<ImVec2> pts;
    for (const auto& [i, p] : trail) pts.push_back(p);
    dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), pal.trail, 0, 2.0f);
  }
  for (const auto& [i, p] : trail) dl->AddRectFilled(ImVec2(p.x - 3.5f, p.y - 3.5f), ImVec2(p.x + 3.5f, p.y + 3.5f), pal.trail);
  // the margin: a segment from μ_E to its foot (its length is written in a corner box below)
  const ImVec2 star = screen(mu_expert);
  const ImVec2 foot_at = draw_margin ? screen(foot) : star;
  const double margin_length = draw_margin ? (mu_expert - foot).norm() : 0.0;
  if (draw_margin) {
    dl->AddLine(star, foot_at, pal.margin, 3.0f);
    dl->AddCircleFilled(foot_at, 4.0f, pal.margin);
  }
  // μ_0..μ_i as dots, the selected one ringed, then μ_E on top
  for (int i : shown) {
    const ImVec2 p = screen(history[i]->mu);
    dl->AddCircleFilled(p, 6.0f, pal.plot_bg);
    dl->AddCircleFilled(p, 5.0f, pal.mu);
  }
  if (!shown.empty() && shown.back() == last) dl->AddCircle(screen(history[last]->mu), 10.5f, pal.text, 0, 2.5f);
  // Teach: what the selected iteration changed — the μ̄ step as an arrow, or the new μ_i ringed
  int step_from = -1;  // the previous record with a μ̄ (arrow mode)
  bool step_ring = false;
  if (last >= 0 && history[last]) {
    if (options.highlight == StepHighlight::kMuBarArrow && usable(history[last]->mu_bar)) {
      for (int i = last - 1; i >= 0 && step_from < 0; --i)
        if (history[i] && usable(history[i]->mu_bar)) step_from = i;
    } else if (options.highlight == StepHighlight::kNewMu && !shown.empty() && shown.back() == last) {
      step_ring = true;
    }
  }
  ImVec2 step_a, step_b;
  if (step_from >= 0) {
    step_a = screen(history[step_from]->mu_bar);
    step_b = screen(history[last]->mu_bar);
    const float dx = step_b.x - step_a.x, dy = step_b.y - step_a.y, len = std::hypot(dx, dy);
    if (len > 4.0f) {
      const float ux = dx / len, uy = dy / len, head = std::min(font * 0.75f, len * 0.6f);
      const ImVec2 base(step_b.x - ux * head, step_b.y - uy * head);
      dl->AddLine(step_a, base, pal.text, 5.5f);
      dl->AddLine(step_a, base, pal.trail, 3.5f);
      dl->AddTriangleFilled(step_b, ImVec2(base.x - uy * head * 0.55f, base.y + ux * head * 0.55f),
                            ImVec2(base.x + uy * head * 0.55f, base.y - ux * head * 0.55f), pal.trail);
      dl->AddTriangle(step_b, ImVec2(base.x - uy * head * 0.55f, base.y + ux * head * 0.55f),
                      ImVec2(base.x + uy * head * 0.55f, base.y - ux * head * 0.55f), pal.text, 1.0f);
    } else {
      step_from = -1;  // μ̄ did not move visibly: nothing to point at
    }
  }
  if (step_ring) dl->AddCircle(screen(history[last]->mu), 16.0f, pal.margin, 0, 3.5f);
  Star(dl, star, font * 0.6f, pal.expert, pal.text);

  // labels: the margin's length in a free corner, μ_E, then the selected, the first and the
  // latest dots; a label that would overlap another (or leave the plot) is left out
  const Box plot_box{p0.x, p0.y, p1.x, p1.y};
  std::vector<Box> taken;  // what labels must not cover: dots, squares, the star, other labels
  const auto free = [&](const Box& b) {
    return b.Inside(plot_box) && std::none_of(taken.begin(), taken.end(), [&](const Box& t) { return t.Overlaps(b); });
  };
  const auto place = [&](ImVec2 p, float r, const std::string& text, ImU32 col, bool rich) {
    const float w = rich ? RichWidth(text) : ImGui::CalcTextSize(text.c_str()).x, h = font;
    const ImVec2 offsets[] = {{r + 2, -h - 1}, {r + 2, 1}, {-r - 2 - w, -h - 1}, {-r - 2 - w, 1}, {-w * 0.5f, -r - h - 2}, {-w * 0.5f, r + 2}};
    for (const ImVec2& o : offsets) {
      const Box b{p.x + o.x, p.y + o.y, p.x + o.x + w, p.y + o.y + h};
      if (!free(b)) continue;
      taken.push_back(b);
      if (rich)
        RichText(dl, ImVec2(b.x0, b.y0), col, text);
      else
        dl->AddText(ImVec2(b.x0, b.y0), col, text.c_str());
      return true;
    }
    return false;
  };
  for (int i : shown) {
    const ImVec2 p = screen(history[i]->mu);
    taken.push_back({p.x - 6, p.y - 6, p.x + 6, p.y + 6});
  }
  for (const auto& [i, p] : trail) taken.push_back({p.x - 4, p.y - 4, p.x + 4, p.y + 4});
  taken.push_back({star.x - font * 0.6f, star.y - font * 0.6f, star.x + font * 0.6f, star.y + font * 0.6f});
  if (draw_margin) {
    // "margin 0.0123": the k-dimensional length, in the first corner free of points
    const std::string text = (foot_is_mu_bar ? "margin ‖μ_E − μ\xCC\x84‖ = " : "distance to hull = ") + FormatLength(margin_length);
    const float w = 5.0f + font * 1.2f + 6.0f + RichWidth(text) + 8.0f, h = font + 6.0f;
    const float in = 6.0f;
    const Box corners[] = {{p1.x - in - w, p0.y + in, p1.x - in, p0.y + in + h},
                           {p0.x + in, p0.y + in, p0.x + in + w, p0.y + in + h},
                           {p1.x - in - w, p1.y - in - h, p1.x - in, p1.y - in},
                           {p0.x + in, p1.y - in - h, p0.x + in + w, p1.y - in}};
    Box box = corners[0];
    for (const Box& c : corners)
      if (free(c)) {
        box = c;
        break;
      }
    dl->AddRectFilled(ImVec2(box.x0, box.y0), ImVec2(box.x1, box.y1), WithAlpha(pal.plot_bg, 235), 4.0f);
    dl->AddRect(ImVec2(box.x0, box.y0), ImVec2(box.x1, box.y1), pal.margin, 4.0f, 0, 1.5f);
    const float cy = (box.y0 + box.y1) * 0.5f;
    dl->AddLine(ImVec2(box.x0 + 5.0f, cy), ImVec2(box.x0 + 5.0f + font * 1.2f, cy), pal.margin, 3.0f);
    RichText(dl, ImVec2(box.x0 + 11.0f + font * 1.2f, box.y0 + 3.0f), pal.text, text);
    taken.push_back(box);
  }
  place(star, font * 0.6f, "μ_E", pal.text, true);
  if (step_from >= 0) {
    place(ImVec2((step_a.x + step_b.x) * 0.5f, (step_a.y + step_b.y) * 0.5f), 4.0f, "μ\xCC\x84 moved", pal.trail, true);
  } else if (step_ring) {
    const std::string it = std::to_string(history[last]->iteration);
    place(screen(history[last]->mu), 17.0f, "new μ_" + (it.size() == 1 ? it : "{" + it + "}"), pal.margin, true);
  }
  std::vector<int> order;
  if (!shown.empty()) {
    order.push_back(shown.back());
    order.push_back(shown.front());
    for (auto it = shown.rbegin(); it != shown.rend(); ++it) order.push_back(*it);
  }
  std::vector<bool> labelled(static_cast<size_t>(n_all), false);
  for (size_t j = 0; j < order.size(); ++j) {
    const int i = order[j];
    if (labelled[static_cast<size_t>(i)]) continue;
    labelled[static_cast<size_t>(i)] = true;
    place(screen(history[i]->mu), i == last ? 11.0f : 6.0f, std::to_string(history[i]->iteration), pal.text, false);
    // the margin's length beside its segment too, when the segment is long enough to point at
    if (j == 0 && draw_margin && std::hypot(foot_at.x - star.x, foot_at.y - star.y) > font * 3.0f)
      place(ImVec2((star.x + foot_at.x) * 0.5f, (star.y + foot_at.y) * 0.5f), 3.0f, FormatLength(margin_length),
            pal.margin, false);
  }
  dl->PopClipRect();

  // hover: the nearest dot, square or star within 12 px
  if (hovered) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    float best = 144.0f;
    int kind = -1, which = -1;  // 0 star, 1 dot, 2 trail square
    const auto consider = [&](ImVec2 p, int kd, int idx) {
      const float d2 = (p.x - m.x) * (p.x - m.x) + (p.y - m.y) * (p.y - m.y);
      if (d2 < best) best = d2, kind = kd, which = idx;
    };
    consider(star, 0, -1);
    for (int i : shown) consider(screen(history[i]->mu), 1, i);
    for (const auto& [i, p] : trail) consider(p, 2, i);
    if (kind == 0) {
      ImGui::SetTooltip("%s", VectorText("expert μ_E", mu_expert, names).c_str());
    } else if (kind == 1 || kind == 2) {
      const learners::IterationRecord& r = *history[which];
      char head[160];
      std::snprintf(head, sizeof head, "iteration %d: %s %.6g%s\n", r.iteration, r.objective_name.c_str(), r.objective,
                    r.converged ? " (converged)" : "");
      const std::string body = kind == 1 ? VectorText("μ_i", r.mu, names) + VectorText("weights w_i", r.weights, names)
                                         : VectorText("mixture point (μ-bar)", r.mu_bar, names);
      ImGui::SetTooltip("%s%s", head, body.c_str());
    }
  }
}

// ============================== convergence ==============================

void ConvergencePlot(const char* id, const std::vector<RunSeries>& runs, int selected,
                     ConvergenceOptions& options, float height) {
  namespace pm = plot;
  const float font = ImGui::GetFontSize();
  ImGui::PushID(id);
  const float top = ImGui::GetCursorScreenPos().y;
  ImGui::Checkbox("log scale", &options.log_scale);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float width = ImGui::GetContentRegionAvail().x;
  const float canvas_h = std::max(height - (origin.y - top), font * 10.0f);
  ImGui::Dummy(ImVec2(width, canvas_h));
  const bool hovered = ImGui::IsItemHovered();
  ImGui::PopID();
  if (width < 120.0f) return;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const Palette pal = CurrentPalette();

  // the curves: objective, ‖μ_E − μ_i‖, ‖μ_E − μ̄_i‖ per run
  struct Curve {
    int run;
    LineStyle style;
    std::vector<std::pair<double, double>> xy;  // iteration, value
    bool same_as_objective = false;             // a ‖μ_E − μ̄_i‖ curve equal to its run's objective
  };
  std::vector<Curve> curves;
  std::vector<std::string> objective_names;
  bool any_mu = false, any_bar = false, bar_is_objective = false;
  double x_lo = INFINITY, x_hi = -INFINITY;
  for (size_t r = 0; r < runs.size(); ++r) {
    if (!runs[r].history) continue;
    Curve obj{static_cast<int>(r), LineStyle::kSolid, {}, false}, dmu{static_cast<int>(r), LineStyle::kDashed, {}, false},
        dbar{static_cast<int>(r), LineStyle::kDotted, {}, false};
    const Eigen::VectorXd& e = runs[r].mu_expert;
    for (const auto& rec : *runs[r].history) {
      if (!rec) continue;
      const double it = rec->iteration;
      x_lo = std::min(x_lo, it), x_hi = std::max(x_hi, it);
      if (std::isfinite(rec->objective)) obj.xy.emplace_back(it, rec->objective);
      if (rec->mu.size() && rec->mu.size() == e.size()) dmu.xy.emplace_back(it, (e - rec->mu).norm());
      if (rec->mu_bar.size() && rec->mu_bar.size() == e.size()) dbar.xy.emplace_back(it, (e - rec->mu_bar).norm());
      if (!rec->objective_name.empty() &&
          std::find(objective_names.begin(), objective_names.end(), rec->objective_name) == objective_names.end())
        objective_names.push_back(rec->objective_name);
    }
    // Abbeel & Ng's margin t(i) is ‖μ_E − μ̄‖ of the same record
    dbar.same_as_objective = !dbar.xy.empty() && dbar.xy.size() == obj.xy.size() &&
                             std::equal(dbar.xy.begin(), dbar.xy.end(), obj.xy.begin(), [](const auto& u, const auto& v) {
                               return u.first == v.first &&
                                      std::abs(u.second - v.second) <= 1e-9 * std::max(1.0, std::abs(v.second));
                             });
    any_mu |= !dmu.xy.empty();
    for (Curve* c : {&obj, &dmu, &dbar})
      if (!c->xy.empty()) curves.push_back(std::move(*c));
  }
  // when every ‖μ_E − μ̄_i‖ curve is its run's objective, it is one curve named twice
  bar_is_objective = std::any_of(curves.begin(), curves.end(), [](const Curve& c) { return c.style == LineStyle::kDotted; }) &&
                     std::all_of(curves.begin(), curves.end(), [](const Curve& c) {
                       return c.style != LineStyle::kDotted || c.same_as_objective;
                     });
  if (bar_is_objective)
    curves.erase(std::remove_if(curves.begin(), curves.end(), [](const Curve& c) { return c.style == LineStyle::kDotted; }),
                 curves.end());
  any_bar = std::any_of(curves.begin(), curves.end(), [](const Curve& c) { return c.style == LineStyle::kDotted; });
  if (curves.empty()) {
    dl->AddRectFilled(origin, ImVec2(origin.x + width, origin.y + canvas_h), pal.plot_bg);
    dl->AddText(ImVec2(origin.x + 8, origin.y + 8), pal.caption, "convergence: no iterations yet");
    return;
  }
  if (!(x_hi > x_lo)) x_hi = x_lo + 1.0;
  const auto color_of = [&](int r) { return runs[r].color ? static_cast<ImU32>(runs[r].color) : pal.series[r % 6]; };

  // y scale: linear from 0, or log-10 with values ≤ 0 clamped to the smallest positive value
  std::vector<double> values;
  for (const Curve& c : curves)
    for (const auto& [x, v] : c.xy) values.push_back(v);
  const double floor_value = pm::SmallestPositive(values);
  const bool log_y = options.log_scale && floor_value > 0.0;
  const bool clamped = log_y && std::any_of(values.begin(), values.end(), [](double v) { return !(v > 0.0); });
  pm::Range yr = pm::DataRange(values);
  if (log_y) {
    const double lo = std::log10(floor_value), hi = std::log10(std::max(yr.hi, floor_value));
    const pm::Range lr = pm::Padded({lo, hi}, 0.05, 1.0);
    yr = {std::pow(10.0, lr.lo), std::pow(10.0, lr.hi)};
  } else {
    yr.lo = std::min(0.0, yr.lo);
    yr = pm::Padded(yr, 0.0, 1.0);
    yr.hi += yr.Span() * 0.05;
    if (yr.lo < 0.0) yr.lo -= yr.Span() * 0.05;
  }
  const auto to_axis = [&](double v) { return log_y ? std::log10(std::max(v, floor_value)) : v; };
  const double a_lo = log_y ? std::log10(yr.lo) : yr.lo, a_hi = log_y ? std::log10(yr.hi) : yr.hi;

  // legend: the runs, then the line styles
  const float line = font * 1.25f;
  const auto legend_items = [&](Legend& L) {
    for (size_t r = 0; r < runs.size(); ++r) {
      if (!runs[r].history) continue;
      const ImU32 c = color_of(static_cast<int>(r));
      L.Item(font * 0.8f, runs[r].label.empty() ? "run " + std::to_string(r + 1) : Escaped(runs[r].label), pal.text,
             [&](ImVec2 a, ImVec2 b) { dl->AddRectFilled(ImVec2(a.x, a.y + 4), ImVec2(b.x, b.y - 4), c); });
    }
    std::string obj = "objective";
    if (!objective_names.empty()) {
      obj += " (";
      for (size_t i = 0; i < objective_names.size(); ++i) obj += (i ? ", " : "") + Escaped(objective_names[i]);
      obj += ")";
    }
    if (bar_is_objective) obj += " = ‖μ_E − μ\xCC\x84_i‖";
    const auto style_item = [&](LineStyle s, const std::string& label) {
      L.Item(font * 1.8f, label, pal.text, [&](ImVec2 a, ImVec2 b) {
        const float cy = (a.y + b.y) * 0.5f;
        StyledPolyline(dl, {ImVec2(a.x, cy), ImVec2(b.x, cy)}, pal.text, s);
      });
    };
    style_item(LineStyle::kSolid, obj);
    if (any_mu) style_item(LineStyle::kDashed, "‖μ_E − μ_i‖");
    if (any_bar) style_item(LineStyle::kDotted, "‖μ_E − μ\xCC\x84_i‖");
  };
  Legend measure{dl, origin.x + 4.0f, origin.x + width - 4.0f, origin.y + 2.0f, origin.x + 4.0f, line, false};
  legend_items(measure);
  const float legend_h = measure.y + line - origin.y;

  // ticks
  const float top_y = origin.y + legend_h + line;
  const float plot_h = std::max(40.0f, canvas_h - (top_y - origin.y) - line * (clamped ? 3.1f : 2.1f));
  std::vector<double> yt, y_axis_ticks;
  std::vector<std::string> yl;
  if (log_y) {
    yt = pm::LogTicks(yr.lo, yr.hi, std::max(2, static_cast<int>(plot_h / (font * 1.8f))));
    for (double v : yt) yl.push_back(pm::FormatLogTick(v)), y_axis_ticks.push_back(std::log10(v));
  } else {
    yt = pm::NiceTicks(yr, std::max(2, static_cast<int>(plot_h / (font * 2.6f))));
    const double step = yt.size() > 1 ? yt[1] - yt[0] : yr.Span();
    for (double v : yt) yl.push_back(pm::FormatTick(v, step)), y_axis_ticks.push_back(v);
  }
  float widest = 0.0f;
  for (const auto& s : yl) widest = std::max(widest, ImGui::CalcTextSize(s.c_str()).x);
  const ImVec2 p0(origin.x + widest + 12.0f, top_y), p1(origin.x + width - 12.0f, top_y + plot_h);
  const pm::Range xr{x_lo, x_hi};
  const double xstep = std::max(1.0, pm::NiceStep(xr.Span(), std::max(2, static_cast<int>((p1.x - p0.x) / (font * 4.0f)))));
  std::vector<double> xt;
  for (double v = std::ceil(x_lo / xstep) * xstep; v <= x_hi + 1e-9; v += xstep) xt.push_back(v);
  std::vector<std::string> xl;
  for (double v : xt) xl.push_back(pm::FormatTick(v, 1.0));
  // the first and last iterations sit 8 px inside the frame, so their markers show whole
  const float inset = 8.0f;
  const auto x_of = [&](double v) {
    return static_cast<float>(p0.x + inset + (v - x_lo) / (x_hi - x_lo) * (p1.x - p0.x - 2.0f * inset));
  };
  const auto y_axis = [&](double a) { return static_cast<float>(p1.y - (a - a_lo) / (a_hi - a_lo) * (p1.y - p0.y)); };

  Legend legend{dl, origin.x + 4.0f, origin.x + width - 4.0f, origin.y + 2.0f, origin.x + 4.0f, line, true};
  legend_items(legend);
  Axes(dl, pal, p0, p1, xt, xl, y_axis_ticks, yl, x_of, y_axis);
  RichText(dl, ImVec2(origin.x + 4.0f, top_y - line), pal.text, log_y ? "value (log scale)" : "value");
  const float xw = ImGui::CalcTextSize("iteration").x;
  dl->AddText(ImVec2((p0.x + p1.x - xw) * 0.5f, p1.y + line * 1.05f), pal.text, "iteration");
  if (options.log_scale && !log_y)
    dl->AddText(ImVec2(p1.x - ImGui::CalcTextSize("linear: no positive values").x, top_y - line), pal.caption,
                "linear: no positive values");
  if (clamped) {
    const std::string note = "log scale: values ≤ 0 drawn at " + FormatLength(floor_value) + ", the smallest positive";
    RichText(dl, ImVec2(origin.x + 4.0f, p1.y + line * 2.1f), pal.caption, note);
  }

  // the curves, then the selected iteration
  dl->PushClipRect(ImVec2(p0.x - 1, p0.y - 1), ImVec2(p1.x + 1, p1.y + 1), true);
  if (log_y) {
    // minor grid: 2..9 × 10^k, fainter than the labelled lines
    const ImU32 minor = WithAlpha(pal.grid, 110);
    for (int e = static_cast<int>(std::floor(a_lo)); e <= static_cast<int>(std::ceil(a_hi)); ++e)
      for (int m = 2; m <= 9; ++m) {
        const double a = e + std::log10(static_cast<double>(m));
        if (a > a_lo && a < a_hi) dl->AddLine(ImVec2(p0.x, y_axis(a)), ImVec2(p1.x, y_axis(a)), minor, 1.0f);
      }
  }
  for (const Curve& c : curves) {
    std::vector<ImVec2> pts;
    for (const auto& [x, v] : c.xy) pts.push_back(ImVec2(x_of(x), y_axis(to_axis(v))));
    const ImU32 col = color_of(c.run);
    StyledPolyline(dl, pts, col, c.style);
    if (pts.size() == 1 || (c.style == LineStyle::kSolid && pts.size() <= 40))
      for (const ImVec2& p : pts) dl->AddCircleFilled(p, 3.5f, col);
  }
  int sel_iteration = -1;
  if (selected >= 0 && !runs.empty() && runs[0].history && selected < static_cast<int>(runs[0].history->size()) &&
      (*runs[0].history)[selected])
    sel_iteration = (*runs[0].history)[selected]->iteration;
  if (sel_iteration >= 0) {
    const float x = x_of(sel_iteration);
    DashedPolyline(dl, {ImVec2(x, p0.y), ImVec2(x, p1.y)}, pal.text, 1.5f, 6.0f, 4.0f);
  }
  dl->PopClipRect();
  if (sel_iteration >= 0) {
    const std::string s = "i = " + std::to_string(sel_iteration);
    const ImVec2 ts = ImGui::CalcTextSize(s.c_str());
    const float x = std::clamp(x_of(sel_iteration) - ts.x * 0.5f, p0.x, p1.x - ts.x);
    dl->AddRectFilled(ImVec2(x - 3, p0.y + 3), ImVec2(x + ts.x + 3, p0.y + 3 + ts.y), WithAlpha(pal.plot_bg, 230), 3.0f);
    dl->AddText(ImVec2(x, p0.y + 3), pal.text, s.c_str());
  }

  // hover: the iteration under the pointer, every run's values there
  if (hovered) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    if (m.x >= p0.x && m.x <= p1.x && m.y >= p0.y && m.y <= p1.y) {
      const double it = std::clamp(std::round(x_lo + (m.x - p0.x - inset) / (p1.x - p0.x - 2.0f * inset) * (x_hi - x_lo)), x_lo, x_hi);
      dl->AddLine(ImVec2(x_of(it), p0.y), ImVec2(x_of(it), p1.y), WithAlpha(pal.text, 90), 1.0f);
      std::string tip;
      char buf[200];
      for (size_t r = 0; r < runs.size(); ++r) {
        if (!runs[r].history) continue;
        for (const auto& rec : *runs[r].history) {
          if (!rec || rec->iteration != static_cast<int>(it)) continue;
          std::snprintf(buf, sizeof buf, "%s, iteration %d\n  %s %.6g\n", runs[r].label.c_str(), rec->iteration,
                        rec->objective_name.c_str(), rec->objective);
          tip += buf;
          const Eigen::VectorXd& e = runs[r].mu_expert;
          if (rec->mu.size() && rec->mu.size() == e.size()) {
            std::snprintf(buf, sizeof buf, "  ‖μ_E − μ_i‖ %.6g\n", (e - rec->mu).norm());
            tip += buf;
          }
          if (rec->mu_bar.size() && rec->mu_bar.size() == e.size()) {
            std::snprintf(buf, sizeof buf, "  ‖μ_E − μ-bar_i‖ %.6g\n", (e - rec->mu_bar).norm());
            tip += buf;
          }
        }
      }
      if (!tip.empty()) ImGui::SetTooltip("%s", tip.c_str());
    }
  }
}

}  // namespace apprentice::gui
