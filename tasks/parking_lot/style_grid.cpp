#include "tasks/parking_lot/style_grid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#include <stb/stb_easy_font.h>

#include "engine/draw_list.h"
#include "engine/file_io.h"
#include "engine/palette.h"
#include "tasks/parking_lot/lot_draw.h"

namespace apprentice::tasks::parking {

PathSummary Summarise(const FeatureMap& map, const Path& path, const Pose& goal) {
  PathSummary s;
  const Eigen::VectorXd raw = map.Raw(path);
  s.length = raw[kLength];
  s.reverse_share = s.length > 0 ? raw[kReverseLength] / s.length : 0.0;
  s.against_share = s.length > 0 ? raw[kAgainstLane] / s.length : 0.0;
  s.cusps = static_cast<int>(std::lround(raw[kCusps]));
  s.min_clearance = std::numeric_limits<double>::infinity();
  for (const PathSample& p : path) s.min_clearance = std::min(s.min_clearance, map.Clearance(p.pose));
  if (path.empty()) s.min_clearance = 0.0;
  s.rear_first = !path.empty() && std::cos(path.back().pose.theta - goal.theta) < 0.0;
  return s;
}

namespace {

// An RGB canvas with alpha blending; y grows downwards (pixel rows).
struct Canvas {
  int w = 0, h = 0;
  std::vector<uint8_t> rgb;
  Canvas(int width, int height) : w(width), h(height), rgb(static_cast<size_t>(width) * height * 3, 255) {}

  void Blend(int x, int y, uint32_t abgr, double coverage = 1.0) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    const double a = ((abgr >> 24) & 0xff) / 255.0 * coverage;
    uint8_t* p = &rgb[(static_cast<size_t>(y) * w + x) * 3];
    const uint32_t c[3] = {abgr & 0xff, (abgr >> 8) & 0xff, (abgr >> 16) & 0xff};
    for (int k = 0; k < 3; ++k) p[k] = static_cast<uint8_t>(std::lround(p[k] * (1 - a) + c[k] * a));
  }
  // a convex polygon (pixel coordinates, either orientation), sampled at pixel centres
  void FillConvex(const std::vector<std::array<double, 2>>& pts, uint32_t abgr) {
    if (pts.size() < 3) return;
    double y0 = pts[0][1], y1 = pts[0][1];
    for (const auto& p : pts) y0 = std::min(y0, p[1]), y1 = std::max(y1, p[1]);
    for (int y = std::max(0, static_cast<int>(std::floor(y0))); y <= std::min(h - 1, static_cast<int>(std::ceil(y1))); ++y) {
      const double yc = y + 0.5;
      double xl = std::numeric_limits<double>::infinity(), xr = -xl;
      for (size_t i = 0; i < pts.size(); ++i) {
        const auto& a = pts[i];
        const auto& b = pts[(i + 1) % pts.size()];
        if ((a[1] <= yc && b[1] > yc) || (b[1] <= yc && a[1] > yc)) {
          const double x = a[0] + (yc - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
          xl = std::min(xl, x), xr = std::max(xr, x);
        }
      }
      for (int x = std::max(0, static_cast<int>(std::ceil(xl - 0.5))); x <= std::min(w - 1, static_cast<int>(std::floor(xr - 0.5))); ++x)
        Blend(x, y, abgr);
    }
  }
  void Line(double x0, double y0, double x1, double y1, uint32_t abgr, double width) {
    const double dx = x1 - x0, dy = y1 - y0, len = std::hypot(dx, dy);
    if (len < 1e-9) return;
    const double nx = -dy / len * 0.5 * width, ny = dx / len * 0.5 * width;
    FillConvex({{x0 + nx, y0 + ny}, {x1 + nx, y1 + ny}, {x1 - nx, y1 - ny}, {x0 - nx, y0 - ny}}, abgr);
  }
  void Disc(double cx, double cy, double r, uint32_t abgr) {
    std::vector<std::array<double, 2>> pts;
    for (int i = 0; i < 20; ++i) {
      const double a = 2 * std::numbers::pi * i / 20;
      pts.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
    }
    FillConvex(pts, abgr);
  }
  void Text(double x, double y, const std::string& text, uint32_t abgr, int scale) {
    static char buffer[60000];
    std::string copy = text;
    const int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, buffer, sizeof buffer);
    for (int q = 0; q < quads; ++q) {
      const float* v = reinterpret_cast<const float*>(buffer + q * 4 * 16);
      FillConvex({{x + v[0] * scale, y + v[1] * scale}, {x + v[8] * scale, y + v[1] * scale},
                  {x + v[8] * scale, y + v[9] * scale}, {x + v[0] * scale, y + v[9] * scale}},
                 abgr);
    }
  }
  int TextWidth(const std::string& text, int scale) {
    std::string copy = text;
    return stb_easy_font_width(copy.data()) * scale;
  }
};

// one tile: the lot's DrawList (painter's order), world → pixels by a uniform scale, y up
void DrawTile(Canvas& c, const StyleGridTile& tile, int x0, int y0, int tw, int th) {
  const Lot& lot = *tile.lot;
  const auto [lo, hi] = lot.Bounds();
  const double margin = 6.0;
  const double s = std::min((tw - 2 * margin) / (hi.x() - lo.x()), (th - 2 * margin) / (hi.y() - lo.y()));
  const double ox = x0 + 0.5 * (tw - s * (hi.x() - lo.x())), oy = y0 + 0.5 * (th + s * (hi.y() - lo.y()));
  auto px = [&](const engine::Vec2& p) { return std::array<double, 2>{ox + s * (p.x - lo.x()), oy - s * (p.y - lo.y())}; };
  engine::DrawList d;
  LotDrawStyle style;
  style.forward = engine::palette::kLearner;
  style.reverse = engine::palette::kDanger;
  DrawLot(lot, &d, style);
  for (const Path& path : tile.paths) {
    DrawPath(path, &d, style);
    if (!path.empty()) DrawCar(lot.car, path.back().pose, engine::palette::kLearner, &d, 0.0, style);
  }
  for (const auto& poly : d.polygons) {
    std::vector<std::array<double, 2>> pts;
    for (const auto& p : poly.points) pts.push_back(px(p));
    if ((poly.fill >> 24) != 0) c.FillConvex(pts, poly.fill);
    if (poly.outline_width > 0 && (poly.outline >> 24) != 0)
      for (size_t i = 0; i < pts.size(); ++i) {
        const auto& a = pts[i];
        const auto& b = pts[(i + 1) % pts.size()];
        c.Line(a[0], a[1], b[0], b[1], poly.outline, 1.0);
      }
  }
  for (const auto& seg : d.segments) {
    const auto a = px(seg.a), b = px(seg.b);
    c.Line(a[0], a[1], b[0], b[1], seg.color, seg.width);
  }
  for (const auto& line : d.polylines) {
    const double width = line.width >= 2.0f ? 3.5 : line.width;  // paths: thick enough for a projector
    for (size_t i = 0; i + 1 < line.points.size(); ++i) {
      const auto a = px(line.points[i]), b = px(line.points[i + 1]);
      c.Line(a[0], a[1], b[0], b[1], line.color, width);
      c.Disc(b[0], b[1], 0.5 * width, line.color);  // round joins
    }
    if (line.closed && line.points.size() > 2) {
      const auto a = px(line.points.back()), b = px(line.points.front());
      c.Line(a[0], a[1], b[0], b[1], line.color, width);
    }
  }
  for (const auto& disc : d.discs) {
    const auto p = px(disc.center);
    c.Disc(p[0], p[1], std::max(4.0, s * disc.radius), disc.outline ? disc.outline : disc.fill);
    c.Disc(p[0], p[1], std::max(3.0, s * disc.radius - 1.0), disc.fill);
  }
}

}  // namespace

Status WriteStyleGridPng(const std::string& path, const std::string& title, const std::vector<std::string>& row_labels,
                         const std::vector<std::string>& column_labels, const std::vector<StyleGridTile>& tiles,
                         int tile_width) {
  const size_t rows = row_labels.size(), cols = column_labels.size();
  if (rows == 0 || cols == 0 || tiles.size() != rows * cols)
    return Error{path + ": the style grid needs rows × columns tiles (" + std::to_string(tiles.size()) + " for " +
                 std::to_string(rows) + " × " + std::to_string(cols) + ")"};
  for (const StyleGridTile& t : tiles)
    if (!t.lot) return Error{path + ": a style-grid tile has no lot"};
  // the tallest lot (width : height) sets the row height, so every tile of a column has one scale
  double aspect = 0.0;
  for (const StyleGridTile& t : tiles) {
    const auto [lo, hi] = t.lot->Bounds();
    aspect = std::max(aspect, (hi.y() - lo.y()) / std::max(1e-9, hi.x() - lo.x()));
  }
  const int label_w = 130, header_h = 70, caption_h = 26, gap = 8;
  const int tile_h = static_cast<int>(std::ceil(tile_width * std::min(aspect, 1.5)));
  const int width = label_w + static_cast<int>(cols) * (tile_width + gap);
  const int height = header_h + static_cast<int>(rows) * (tile_h + caption_h + gap) + 30;
  Canvas c(width, height);
  const uint32_t ink = engine::palette::kInk;
  c.Text(10, 8, title, ink, 3);
  for (size_t j = 0; j < cols; ++j)
    c.Text(label_w + j * (tile_width + gap) + 0.5 * (tile_width - c.TextWidth(column_labels[j], 3)), header_h - 28,
           column_labels[j], ink, 3);
  for (size_t i = 0; i < rows; ++i) {
    const int y = header_h + static_cast<int>(i) * (tile_h + caption_h + gap);
    c.Text(8, y + 0.5 * tile_h - 10, row_labels[i], ink, 3);
    for (size_t j = 0; j < cols; ++j) {
      const StyleGridTile& t = tiles[i * cols + j];
      const int x = label_w + static_cast<int>(j) * (tile_width + gap);
      DrawTile(c, t, x, y, tile_width, tile_h);
      c.Text(x + 4, y + tile_h + 4, t.caption, ink, 2);
    }
  }
  c.Text(10, height - 26, "blue: forward, red: reverse, yellow disc: cusp; the car at the end (headlights = its front)",
         ink, 2);
  std::string png;
  const auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<size_t>(size));
  };
  if (!stbi_write_png_to_func(append, &png, c.w, c.h, 3, c.rgb.data(), c.w * 3))
    return Error{path + ": PNG encoding failed"};
  return engine::WriteFileAtomic(path, png);
}

}  // namespace apprentice::tasks::parking
