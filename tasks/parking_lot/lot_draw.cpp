#include "tasks/parking_lot/lot_draw.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tasks/parking_lot/car.h"

namespace apprentice::tasks::parking {
namespace {

engine::Vec2 V(const Vec2& p) { return {static_cast<float>(p.x()), static_cast<float>(p.y())}; }

// true when every turn of the closed polygon has the same sense (collinear vertices allowed)
bool IsConvex(const std::vector<Vec2>& polygon) {
  int sense = 0;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2 a = polygon[(i + 1) % n] - polygon[i], b = polygon[(i + 2) % n] - polygon[(i + 1) % n];
    const double cross = a.x() * b.y() - a.y() * b.x();
    const int s = cross > 1e-12 ? 1 : cross < -1e-12 ? -1 : 0;
    if (s != 0 && sense != 0 && s != sense) return false;
    if (s != 0) sense = s;
  }
  return true;
}

// a simple polygon (either orientation), filled: one anti-aliased polygon when it is convex (boxes
// always are), else counter-clockwise triangles without anti-aliasing, which would show their
// shared edges as seams
void FillPolygon(const std::vector<Vec2>& polygon, uint32_t fill, engine::DrawList* out) {
  if (IsConvex(polygon)) {
    engine::Polygon p;
    for (const Vec2& v : polygon) p.points.push_back(V(v));
    if (SignedArea2(polygon) < 0) std::reverse(p.points.begin(), p.points.end());
    p.fill = fill;
    out->polygons.push_back(std::move(p));
    return;
  }
  for (const auto& t : Triangulate(polygon)) {
    engine::Polygon p;
    const bool ccw = (t[1] - t[0]).x() * (t[2] - t[0]).y() - (t[1] - t[0]).y() * (t[2] - t[0]).x() > 0;
    p.points = ccw ? std::vector<engine::Vec2>{V(t[0]), V(t[1]), V(t[2])}
                   : std::vector<engine::Vec2>{V(t[0]), V(t[2]), V(t[1])};
    p.fill = fill;
    p.antialiased = false;
    out->polygons.push_back(std::move(p));
  }
}

void Outline(const std::vector<Vec2>& polygon, uint32_t color, float width, engine::DrawList* out) {
  engine::Polyline l;
  for (const Vec2& p : polygon) l.points.push_back(V(p));
  l.color = color;
  l.width = width;
  l.closed = true;
  out->polylines.push_back(std::move(l));
}

std::vector<Vec2> BoxOutline(const OrientedBox& box) {
  const auto c = box.Corners();
  return {c.begin(), c.end()};
}

}  // namespace

void DrawLot(const Lot& lot, engine::DrawList* out, const LotDrawStyle& style) {
  if (lot.boundary.size() >= 3) FillPolygon(lot.boundary, style.ground, out);
  if (lot.boundary.size() >= 2) Outline(lot.boundary, style.boundary, 2.0f, out);
  for (const Obstacle& o : lot.obstacles) {
    const std::vector<Vec2> outline = o.Outline();
    if (outline.size() < 3) continue;
    FillPolygon(outline, o.kind == "car" ? style.car_obstacle : style.other_obstacle, out);
    Outline(outline, style.outline, 1.0f, out);
  }
  for (const Lane& l : lot.lanes) {
    out->segments.push_back({V(l.from), V(l.to), style.lane, 2.0f});
    if (l.two_way) continue;
    // an arrow head at the end: two 1 m strokes at ±25° back from the direction of travel
    const Vec2 d = (l.to - l.from).normalized();
    for (double a : {0.436, -0.436}) {
      const Vec2 back(-(d.x() * std::cos(a) - d.y() * std::sin(a)), -(d.x() * std::sin(a) + d.y() * std::cos(a)));
      out->segments.push_back({V(l.to), V(l.to + back), style.lane, 2.0f});
    }
  }
  for (const GoalSpot& g : lot.goals) {
    Outline(BoxOutline(lot.car.FootprintAt(g.pose)), style.goal, 2.0f, out);
    engine::Text t;
    t.anchor = V(g.pose.Position());
    t.text = g.name;
    t.color = style.goal;
    t.min_pixels_per_unit = 4.0f;
    out->texts.push_back(std::move(t));
  }
  Outline(BoxOutline(lot.car.FootprintAt(lot.start)), style.car, 1.0f, out);
}

void DrawCar(const CarShape& car, const Pose& pose, uint32_t color, engine::DrawList* out, double steer,
             const LotDrawStyle& style) {
  engine::Polygon body;
  for (const Vec2& p : BoxOutline(car.FootprintAt(pose))) body.points.push_back(V(p));  // counter-clockwise
  body.fill = color;
  body.outline = style.outline;
  body.outline_width = 1.0f;
  out->polygons.push_back(std::move(body));
  // wheels 0.7 × 0.25 m, at ±(L/2 − 0.8) along and ±(W/2 − 0.2) across
  const Vec2 f(std::cos(pose.theta), std::sin(pose.theta));
  const Vec2 left(-f.y(), f.x());
  const double along = 0.5 * car.length - 0.8, across = 0.5 * car.width - 0.2;
  for (int front = 0; front < 2; ++front)
    for (int side = -1; side <= 1; side += 2) {
      const Vec2 c = pose.Position() + (front ? along : -along) * f + side * across * left;
      const double heading = pose.theta + (front ? std::clamp(steer, -1.0, 1.0) * std::numbers::pi / 6 : 0.0);
      engine::Polygon wheel;
      for (const Vec2& p : BoxOutline({c, heading, 0.7, 0.25})) wheel.points.push_back(V(p));
      wheel.fill = style.wheel;
      out->polygons.push_back(std::move(wheel));
    }
  // which end is the front, at a glance: a dark windscreen across the front third (a trapezoid
  // narrowing towards the nose) and two headlights at the front corners
  const double half_l = 0.5 * car.length, half_w = 0.5 * car.width;
  const Vec2 o = pose.Position();
  auto at = [&](double a, double c) { return V(o + a * f + c * left); };
  engine::Polygon screen;  // counter-clockwise: rear-right, front-right, front-left, rear-left
  screen.points = {at(0.12 * half_l, -0.8 * half_w), at(0.45 * half_l, -0.65 * half_w),
                   at(0.45 * half_l, 0.65 * half_w), at(0.12 * half_l, 0.8 * half_w)};
  screen.fill = style.windscreen;
  out->polygons.push_back(std::move(screen));
  for (int side = -1; side <= 1; side += 2) {
    engine::Polygon light;
    for (const Vec2& p : BoxOutline({o + (half_l - 0.15) * f + side * (half_w - 0.35) * left, pose.theta, 0.3, 0.45}))
      light.points.push_back(V(p));
    light.fill = style.headlight;
    light.outline = style.outline;
    light.outline_width = 1.0f;
    out->polygons.push_back(std::move(light));
  }
  out->segments.push_back({V(pose.Position()), V(pose.Position() + 0.5 * car.length * f), style.outline, 2.0f});
}

void DrawPath(const Path& path, engine::DrawList* out, const LotDrawStyle& style) {
  if (path.size() < 2) return;
  engine::Polyline run;
  bool reverse = path[1].reverse;
  run.points.push_back(V(path[0].pose.Position()));
  for (size_t i = 1; i < path.size(); ++i) {
    if (path[i].reverse != reverse) {
      // a cusp at the previous sample: close this run, mark it, start the next there
      run.color = reverse ? style.reverse : style.forward;
      run.width = 2.0f;
      const engine::Vec2 at = run.points.back();
      out->polylines.push_back(std::move(run));
      out->discs.push_back({at, 0.3f, style.cusp, style.outline, 1.0f});
      run = engine::Polyline{};
      run.points.push_back(at);
      reverse = path[i].reverse;
    }
    run.points.push_back(V(path[i].pose.Position()));
  }
  run.color = reverse ? style.reverse : style.forward;
  run.width = 2.0f;
  out->polylines.push_back(std::move(run));
}

}  // namespace apprentice::tasks::parking
