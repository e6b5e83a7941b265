#include "tasks/gridworld/gridworld_draw.h"

#include "engine/palette.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace apprentice::tasks::gridworld {

using engine::DrawList;
using engine::PackRgba;
using engine::Vec2;

namespace {

struct Rgb {
  float r, g, b;
};

uint32_t Pack(Rgb c) {
  auto q = [](float v) { return static_cast<uint32_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  return PackRgba(q(c.r), q(c.g), q(c.b));
}

Rgb Mix(Rgb a, Rgb b, float t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}

// piecewise-linear lookup in a small table of stops spread evenly over [0, 1]
template <size_t N>
Rgb Lookup(const std::array<Rgb, N>& stops, double t) {
  t = std::clamp(t, 0.0, 1.0) * (N - 1);
  const size_t i = std::min(static_cast<size_t>(t), N - 2);
  return Mix(stops[i], stops[i + 1], static_cast<float>(t - i));
}

// viridis, 9 stops
constexpr std::array<Rgb, 9> kViridis{{{0.267f, 0.005f, 0.329f},
                                       {0.283f, 0.141f, 0.458f},
                                       {0.254f, 0.265f, 0.530f},
                                       {0.207f, 0.372f, 0.553f},
                                       {0.164f, 0.471f, 0.558f},
                                       {0.128f, 0.567f, 0.551f},
                                       {0.135f, 0.659f, 0.518f},
                                       {0.478f, 0.821f, 0.318f},
                                       {0.993f, 0.906f, 0.144f}}};
// ColorBrewer RdBu (red = low/negative, blue = high/positive), 7 stops
constexpr std::array<Rgb, 7> kRdBu{{{0.698f, 0.094f, 0.169f},
                                    {0.839f, 0.376f, 0.302f},
                                    {0.957f, 0.647f, 0.510f},
                                    {0.969f, 0.969f, 0.969f},
                                    {0.573f, 0.773f, 0.871f},
                                    {0.263f, 0.576f, 0.765f},
                                    {0.129f, 0.400f, 0.675f}}};

}  // namespace

uint32_t ColorScale::ColorOf(double v) const {
  if (!std::isfinite(v)) return PackRgba(128, 128, 128);
  if (diverging) {
    const double m = std::max(std::abs(lo), std::abs(hi));
    return Pack(Lookup(kRdBu, m > 0 ? 0.5 + 0.5 * v / m : 0.5));
  }
  return Pack(Lookup(kViridis, hi > lo ? (v - lo) / (hi - lo) : 0.5));
}

ColorScale ColorScale::Fit(const Eigen::VectorXd& values, bool allow_diverging) {
  ColorScale s;
  if (values.size() == 0) return s;
  s.lo = values.minCoeff();
  s.hi = values.maxCoeff();
  s.diverging = allow_diverging && s.lo < 0.0 && s.hi > 0.0;
  if (s.diverging) {
    const double m = std::max(-s.lo, s.hi);
    s.lo = -m;
    s.hi = m;
  } else if (s.hi - s.lo < 1e-12) {
    s.lo -= 0.5;
    s.hi += 0.5;
  }
  return s;
}

uint32_t ContrastingText(uint32_t bg) {
  const double r = (bg & 0xff) / 255.0, g = ((bg >> 8) & 0xff) / 255.0, b = ((bg >> 16) & 0xff) / 255.0;
  const double luminance = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  return luminance > 0.5 ? PackRgba(0, 0, 0) : PackRgba(255, 255, 255);
}

Vec2 CellCenter(Cell c) { return {c.x + 0.5f, c.y + 0.5f}; }

void DrawTerrain(const GridWorld& world, uint64_t version, DrawList* out) {
  engine::CellField field;
  field.width = world.width;
  field.height = world.height;
  field.version = version;
  field.colors.resize(world.NumCells());
  for (int s = 0; s < world.NumCells(); ++s) {
    const int t = world.terrain.empty() ? 0 : world.terrain[s];
    field.colors[s] = t < static_cast<int>(world.terrains.size()) ? world.terrains[t].color
                                                                  : PackRgba(255, 0, 255);
  }
  out->fields.push_back(std::move(field));

  const float w = static_cast<float>(world.width), h = static_cast<float>(world.height);
  if (world.width <= 40 && world.height <= 40) {
    const uint32_t line = PackRgba(0, 0, 0, 60);
    for (int x = 1; x < world.width; ++x) out->segments.push_back({{float(x), 0}, {float(x), h}, line, 1.0f});
    for (int y = 1; y < world.height; ++y) out->segments.push_back({{0, float(y)}, {w, float(y)}, line, 1.0f});
  }
  if (world.macro_cell > 0) {
    const uint32_t line = PackRgba(30, 30, 30, 150);
    for (int x = world.macro_cell; x < world.width; x += world.macro_cell)
      out->segments.push_back({{float(x), 0}, {float(x), h}, line, 2.0f});
    for (int y = world.macro_cell; y < world.height; y += world.macro_cell)
      out->segments.push_back({{0, float(y)}, {w, float(y)}, line, 2.0f});
  }
  engine::Polyline border;
  border.points = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  border.closed = true;
  border.color = PackRgba(20, 20, 20);
  border.width = 2.0f;
  out->polylines.push_back(std::move(border));
}

void DrawTerrainBoundaries(const GridWorld& world, DrawList* out) {
  const uint32_t dark = PackRgba(20, 20, 20, 220);
  for (int y = 0; y < world.height; ++y) {
    for (int x = 0; x < world.width; ++x) {
      const int t = world.TerrainAt({x, y});
      const float fx = static_cast<float>(x), fy = static_cast<float>(y);
      if (x + 1 < world.width && world.TerrainAt({x + 1, y}) != t)
        out->segments.push_back({{fx + 1, fy}, {fx + 1, fy + 1}, dark, 2.5f});
      if (y + 1 < world.height && world.TerrainAt({x, y + 1}) != t)
        out->segments.push_back({{fx, fy + 1}, {fx + 1, fy + 1}, dark, 2.5f});
    }
  }
}

void DrawScalarField(const GridWorld& world, const Eigen::VectorXd& values, const ColorScale& scale,
                     uint64_t version, DrawList* out) {
  if (values.size() != world.NumCells()) return;
  engine::CellField field;
  field.width = world.width;
  field.height = world.height;
  field.version = version;
  field.colors.resize(world.NumCells());
  for (int s = 0; s < world.NumCells(); ++s) field.colors[s] = scale.ColorOf(values[s]);
  out->fields.push_back(std::move(field));
}

void DrawCellNumbers(const GridWorld& world, const Eigen::VectorXd& values,
                     const std::vector<uint32_t>& background, float min_pixels_per_unit,
                     DrawList* out, float raise) {
  if (values.size() != world.NumCells()) return;
  for (int s = 0; s < world.NumCells(); ++s) {
    const double v = values[s];
    char buf[32];
    if (std::abs(v) >= 99.95)
      std::snprintf(buf, sizeof buf, "%.0f", v);
    else
      std::snprintf(buf, sizeof buf, "%.1f", v);
    engine::Text t;
    t.anchor = CellCenter(world.CellOf(s));
    t.anchor.y += raise;
    t.text = buf;
    t.color = background.size() == static_cast<size_t>(values.size()) ? ContrastingText(background[s]) : PackRgba(0, 0, 0);
    t.size = 0.8f;
    t.min_pixels_per_unit = min_pixels_per_unit;
    out->texts.push_back(std::move(t));
  }
}

void DrawMarkers(const GridWorld& world, DrawList* out) {
  const bool every_cell = world.starts.empty();
  if (!every_cell) {
    // an inset outline of the cell and a small "S" in its lower-left corner, leaving the centre to
    // arrows, numbers and paths
    for (const Cell& c : world.starts) {
      const float x0 = c.x + 0.06f, y0 = c.y + 0.06f, x1 = c.x + 0.94f, y1 = c.y + 0.94f;
      out->polylines.push_back({{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, PackRgba(20, 20, 20), 3.0f, true});
      const Vec2 corner{c.x + 0.17f, c.y + 0.17f};
      out->discs.push_back({corner, 0.135f, PackRgba(255, 255, 255, 240), PackRgba(20, 20, 20), 1.5f});
      out->texts.push_back({corner, "S", PackRgba(20, 20, 20), 0.65f, true, 40.0f});
    }
  }
  if (world.goal) {
    const Vec2 c = CellCenter(*world.goal);
    engine::Polygon star;
    for (int i = 0; i < 10; ++i) {
      const double angle = M_PI / 2 + i * M_PI / 5;
      const double r = (i % 2 == 0) ? 0.44 : 0.2;
      star.points.push_back({static_cast<float>(c.x + r * std::cos(angle)),
                             static_cast<float>(c.y + r * std::sin(angle))});
    }
    // a star is not convex: draw it as a fan of triangles around the centre
    for (int i = 0; i < 10; ++i) {
      engine::Polygon tri;
      tri.points = {c, star.points[i], star.points[(i + 1) % 10]};
      tri.fill = engine::palette::kGoal;
      out->polygons.push_back(std::move(tri));
    }
    engine::Polyline outline{star.points, PackRgba(60, 40, 0), 2.0f, true};
    out->polylines.push_back(std::move(outline));
  }
}

void DrawPolicyArrows(const GridWorld& world, const engine::Policy& policy, int stride, DrawList* out,
                      bool compact) {
  if (policy.num_states() != world.NumCells() || !policy.IsDeterministic()) return;
  stride = std::max(1, stride);
  const uint32_t color = PackRgba(15, 15, 15, 220);
  static constexpr float kDx[] = {1, 0, -1, 0, 0};
  static constexpr float kDy[] = {0, 1, 0, -1, 0};
  const float len = (compact ? 0.24f : 0.38f) * stride;
  const float width = stride == 1 ? 2.5f : 2.0f;
  for (int y = stride / 2; y < world.height; y += stride) {
    for (int x = stride / 2; x < world.width; x += stride) {
      const Cell cell{x, y};
      if (world.goal && *world.goal == cell && world.goal_terminal) continue;
      const int a = policy.Action(world.StateOf(cell));
      Vec2 c = CellCenter(cell);
      if (compact) c.y -= 0.2f * stride;
      if (a < 0 || a > 4) continue;
      if (a == 4) {
        out->discs.push_back({c, 0.08f * stride, color, 0, 0});
        continue;
      }
      const float dx = kDx[a], dy = kDy[a];
      const Vec2 tail{c.x - dx * len, c.y - dy * len};
      const Vec2 tip{c.x + dx * len, c.y + dy * len};
      const float head = (compact ? 0.17f : 0.22f) * stride;
      const Vec2 base{tip.x - dx * head, tip.y - dy * head};
      out->segments.push_back({tail, base, color, width});
      engine::Polygon tri;
      tri.points = {tip, {base.x - dy * head * 0.6f, base.y + dx * head * 0.6f},
                    {base.x + dy * head * 0.6f, base.y - dx * head * 0.6f}};
      tri.fill = color;
      out->polygons.push_back(std::move(tri));
    }
  }
}

void DrawTrajectory(const GridWorld& world, const engine::Trajectory& trajectory, uint32_t color,
                    float width, DrawList* out) {
  if (trajectory.states.empty()) return;
  engine::Polyline line;
  line.color = color;
  line.width = width;
  for (StateId s : trajectory.states) line.points.push_back(CellCenter(world.CellOf(s)));
  out->discs.push_back({line.points.front(), 0.18f, color, PackRgba(255, 255, 255), 1.5f});
  if (line.points.size() >= 2) {
    // the arrow head points along the last move that went somewhere
    Vec2 tip = line.points.back(), from = tip;
    for (size_t i = line.points.size() - 1; i-- > 0;) {
      if (line.points[i].x != tip.x || line.points[i].y != tip.y) {
        from = line.points[i];
        break;
      }
    }
    const float dx = tip.x - from.x, dy = tip.y - from.y;
    const float n = std::sqrt(dx * dx + dy * dy);
    if (n > 0) {
      const float ux = dx / n, uy = dy / n, head = 0.34f;
      engine::Polygon tri;
      tri.points = {{tip.x + ux * 0.1f, tip.y + uy * 0.1f},
                    {tip.x - ux * head - uy * head * 0.6f, tip.y - uy * head + ux * head * 0.6f},
                    {tip.x - ux * head + uy * head * 0.6f, tip.y - uy * head - ux * head * 0.6f}};
      tri.fill = color;
      out->polygons.push_back(std::move(tri));
    }
  }
  out->polylines.push_back(std::move(line));
}

void DrawAgent(const GridWorld& world, Cell cell, uint32_t color, DrawList* out) {
  (void)world;
  out->discs.push_back({CellCenter(cell), 0.32f, color, PackRgba(255, 255, 255), 3.0f});
}

void DrawCellRect(Cell a, Cell b, uint32_t color, float width, DrawList* out) {
  const float x0 = static_cast<float>(std::min(a.x, b.x)), x1 = static_cast<float>(std::max(a.x, b.x) + 1);
  const float y0 = static_cast<float>(std::min(a.y, b.y)), y1 = static_cast<float>(std::max(a.y, b.y) + 1);
  out->polylines.push_back({{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, color, width, true});
}

Eigen::VectorXd StateRewards(const engine::TabularMdp& mdp, const Eigen::VectorXd& weights) {
  if (weights.size() != mdp.num_features()) return {};
  return mdp.state_features * weights;
}

}  // namespace apprentice::tasks::gridworld
