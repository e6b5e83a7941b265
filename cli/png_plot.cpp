#include "cli/png_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#include <string>

#include "engine/file_io.h"
#include <stb/stb_easy_font.h>

namespace apprentice::cli {
namespace {

struct Canvas {
  int w, h;
  std::vector<uint8_t> rgb;
  Canvas(int w_, int h_) : w(w_), h(h_), rgb(static_cast<size_t>(w_) * h_ * 3, 255) {}
  void Set(int x, int y, uint32_t c) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    uint8_t* p = &rgb[(static_cast<size_t>(y) * w + x) * 3];
    p[0] = (c >> 16) & 255, p[1] = (c >> 8) & 255, p[2] = c & 255;
  }
  void Rect(int x0, int y0, int x1, int y1, uint32_t c) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) Set(x, y, c);
  }
  void Line(double x0, double y0, double x1, double y1, uint32_t c, int thick) {
    const int n = static_cast<int>(std::max(std::abs(x1 - x0), std::abs(y1 - y0))) + 1;
    for (int i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) / n;
      const int x = static_cast<int>(std::lround(x0 + t * (x1 - x0)));
      const int y = static_cast<int>(std::lround(y0 + t * (y1 - y0)));
      Rect(x - thick / 2, y - thick / 2, x - thick / 2 + thick, y - thick / 2 + thick, c);
    }
  }
  // stb_easy_font quads, scaled by `scale`; `vertical` rotates the text to read bottom-up
  void Text(double x, double y, const std::string& text, uint32_t c, int scale = 2, bool vertical = false) {
    static char buffer[60000];
    std::string copy = text;
    const int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, buffer, sizeof buffer);
    for (int q = 0; q < quads; ++q) {
      const float* v = reinterpret_cast<const float*>(buffer + q * 4 * 16);
      const float qx0 = v[0], qy0 = v[1], qx1 = v[2 * 4], qy1 = v[2 * 4 + 1];
      if (!vertical) {
        Rect(static_cast<int>(x + qx0 * scale), static_cast<int>(y + qy0 * scale),
             static_cast<int>(x + qx1 * scale), static_cast<int>(y + qy1 * scale), c);
      } else {
        Rect(static_cast<int>(x + qy0 * scale), static_cast<int>(y - qx1 * scale),
             static_cast<int>(x + qy1 * scale), static_cast<int>(y - qx0 * scale), c);
      }
    }
  }
  int TextWidth(const std::string& text, int scale = 2) {
    std::string copy = text;
    return stb_easy_font_width(copy.data()) * scale;
  }
};

std::string Format(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

Status WritePlotPng(const std::string& path, const PlotSpec& spec) {
  auto tx = [&](double v) { return spec.log_x ? std::log10(v) : v; };
  auto ty = [&](double v) { return spec.log_y ? std::log10(v) : v; };
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (const PlotSeries& s : spec.series)
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if ((spec.log_x && s.x[i] <= 0) || (spec.log_y && s.y[i] <= 0)) continue;
      x_lo = std::min(x_lo, tx(s.x[i])), x_hi = std::max(x_hi, tx(s.x[i]));
      y_lo = std::min(y_lo, ty(s.y[i])), y_hi = std::max(y_hi, ty(s.y[i]));
    }
  if (!std::isfinite(x_lo) || !std::isfinite(y_lo)) return Error{path + ": nothing to plot"};
  if (spec.log_y) y_lo = std::floor(y_lo), y_hi = std::ceil(y_hi);
  if (spec.log_x) x_lo = std::floor(x_lo), x_hi = std::ceil(x_hi);
  if (x_hi <= x_lo) x_hi = x_lo + 1;
  if (y_hi <= y_lo) y_hi = y_lo + 1;
  if (!spec.log_y) {
    const double pad = 0.05 * (y_hi - y_lo);
    y_lo = std::min(0.0, y_lo - pad), y_hi += pad;
  }
  if (spec.y_min < spec.y_max) y_lo = ty(spec.y_min), y_hi = ty(spec.y_max);

  // the legend's size first: below the axes it makes the image taller
  const int box_h = static_cast<int>(spec.series.size()) * 22 + 12;
  Canvas c(spec.width, spec.height + (spec.legend_below ? box_h + 10 : 0));
  const int left = 110, right = spec.width - 30, top = 50, bottom = spec.height - 70;
  auto px = [&](double v) { return left + (tx(v) - x_lo) / (x_hi - x_lo) * (right - left); };
  auto py = [&](double v) { return bottom - (ty(v) - y_lo) / (y_hi - y_lo) * (bottom - top); };
  const uint32_t grid = 0xe0e0e0, ink = 0x202020;

  // ticks: decades on log axes, 5 even steps otherwise
  auto ticks = [](double lo, double hi, bool log) {
    std::vector<double> t;
    if (log) {
      for (double e = lo; e <= hi + 1e-9; e += 1.0) t.push_back(std::pow(10.0, e));
      return t;
    }
    // a 1-2-5 step giving about five intervals
    const double raw = (hi - lo) / 5.0;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    const double step = raw / mag < 1.5 ? mag : raw / mag < 3.5 ? 2 * mag : raw / mag < 7.5 ? 5 * mag : 10 * mag;
    for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step)
      t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
    return t;
  };
  for (double v : ticks(x_lo, x_hi, spec.log_x)) {
    const double x = spec.log_x ? px(v) : left + (v - x_lo) / (x_hi - x_lo) * (right - left);
    c.Line(x, top, x, bottom, grid, 1);
    const std::string label = Format(v);
    c.Text(x - c.TextWidth(label) / 2.0, bottom + 8, label, ink);
  }
  for (double v : ticks(y_lo, y_hi, spec.log_y)) {
    const double y = spec.log_y ? py(v) : bottom - (v - y_lo) / (y_hi - y_lo) * (bottom - top);
    c.Line(left, y, right, y, grid, 1);
    const std::string label = Format(v);
    c.Text(left - 8 - c.TextWidth(label), y - 6, label, ink);
  }
  c.Line(left, bottom, right, bottom, ink, 2);
  c.Line(left, top, left, bottom, ink, 2);
  // the title starts over the plot area, moved left as far as the margin when it would not fit
  const double title_x = std::max(8.0, std::min<double>(left, spec.width - 8 - c.TextWidth(spec.title)));
  c.Text(title_x, 16, spec.title, ink, 2);
  c.Text((left + right) / 2.0 - c.TextWidth(spec.x_label) / 2.0, spec.height - 30, spec.x_label, ink);
  c.Text(8, (top + bottom) / 2.0 + c.TextWidth(spec.y_label) / 2.0, spec.y_label, ink, 2, true);

  int legend_y = top + 10;
  for (const PlotSeries& s : spec.series) {
    bool have = false;
    double lx = 0, ly = 0;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (spec.log_x && s.x[i] <= 0) || (spec.log_y && s.y[i] <= 0))
        continue;
      const double x = px(s.x[i]), y = py(s.y[i]);
      if (i < s.error.size() && std::isfinite(s.error[i]) && s.error[i] > 0) {
        // ± error, clipped to the axes (and, on a log axis, to positive values)
        const double hi = s.y[i] + s.error[i], lo = s.y[i] - s.error[i];
        const double y_hi = std::max<double>(top, py(hi));
        const double y_lo = spec.log_y && lo <= 0 ? bottom : std::min<double>(bottom, py(lo));
        c.Line(x, y_lo, x, y_hi, s.rgb, 1);
        c.Line(x - 4, y_hi, x + 4, y_hi, s.rgb, 1), c.Line(x - 4, y_lo, x + 4, y_lo, s.rgb, 1);
      }
      if (have) c.Line(lx, ly, x, y, s.rgb, 3);
      c.Rect(static_cast<int>(x) - 3, static_cast<int>(y) - 3, static_cast<int>(x) + 4, static_cast<int>(y) + 4, s.rgb);
      lx = x, ly = y, have = true;
    }
  }
  // the legend in a boxed corner (bottom right, or top right when `legend_top`), or under the axes
  int widest = 0;
  for (const PlotSeries& s : spec.series) widest = std::max(widest, c.TextWidth(s.label));
  const int box_w = widest + 60;
  const int bx = spec.legend_below ? left : right - box_w - 10;
  const int by = spec.legend_below ? spec.height : spec.legend_top ? top + 10 : bottom - box_h - 10;
  c.Rect(bx, by, bx + box_w, by + box_h, 0xffffff);
  c.Line(bx, by, bx + box_w, by, grid, 1), c.Line(bx, by + box_h, bx + box_w, by + box_h, grid, 1);
  c.Line(bx, by, bx, by + box_h, grid, 1), c.Line(bx + box_w, by, bx + box_w, by + box_h, grid, 1);
  legend_y = by + 8;
  for (const PlotSeries& s : spec.series) {
    c.Line(bx + 10, legend_y + 7, bx + 40, legend_y + 7, s.rgb, 4);
    c.Text(bx + 48, legend_y, s.label, ink);
    legend_y += 22;
  }
  // encoded in memory, then written atomically (engine::WriteFileAtomic)
  std::string png;
  const auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<size_t>(size));
  };
  if (!stbi_write_png_to_func(append, &png, c.w, c.h, 3, c.rgb.data(), c.w * 3))
    return Error{engine::SanitizeUtf8(path) + ": PNG encoding failed"};
  return engine::WriteFileAtomic(path, png);
}

}  // namespace apprentice::cli
