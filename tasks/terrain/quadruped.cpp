#include "tasks/terrain/quadruped.h"

#include "engine/palette.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace apprentice::tasks::terrain {

const char* LegName(int leg) {
  static const char* kNames[] = {"LF", "RF", "LH", "RH"};
  return leg >= 0 && leg < 4 ? kNames[leg] : "?";
}

Point HipPosition(const QuadrupedParams& q, const BodyPose& pose, int leg) {
  const double fx = (leg == kLF || leg == kRF) ? q.hip_x : -q.hip_x;
  const double fy = (leg == kLF || leg == kLH) ? q.hip_y : -q.hip_y;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  return {pose.position.x + c * fx - s * fy, pose.position.y + s * fx + c * fy};
}

BodyPath::BodyPath(std::vector<Point> points) : points_(std::move(points)) {
  double s = 0;
  for (size_t k = 0; k < points_.size(); ++k) {
    if (k > 0) s += std::hypot(points_[k].x - points_[k - 1].x, points_[k].y - points_[k - 1].y);
    s_.push_back(s);
  }
}

Point BodyPath::PointAt(double s) const {
  if (points_.empty()) return {};
  if (s <= 0 || points_.size() == 1) return points_.front();
  if (s >= Length()) return points_.back();
  const size_t k = static_cast<size_t>(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin());
  const double len = s_[k] - s_[k - 1];
  const double t = len > 0 ? (s - s_[k - 1]) / len : 0.0;
  return {points_[k - 1].x + t * (points_[k].x - points_[k - 1].x), points_[k - 1].y + t * (points_[k].y - points_[k - 1].y)};
}

BodyPose BodyPath::PoseAt(double s, double smoothing) const {
  BodyPose pose;
  pose.position = PointAt(s);
  const double s0 = std::max(0.0, std::min(s - smoothing, Length() - 2 * smoothing));
  const double s1 = std::min(Length(), std::max(s + smoothing, 2 * smoothing));
  const Point a = PointAt(s0), b = PointAt(s1);
  pose.yaw = (a.x == b.x && a.y == b.y) ? 0.0 : std::atan2(b.y - a.y, b.x - a.x);
  return pose;
}

double GroundUnderBody(const QuadrupedParams& q, const HeightMap& map, const BodyPose& pose) {
  double sum = 0;
  int n = 0;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  for (int a = -2; a <= 2; ++a)
    for (int b = -2; b <= 2; ++b) {
      const double fx = q.hip_x * a / 2.0, fy = q.hip_y * b / 2.0;
      sum += map.Sample({pose.position.x + c * fx - s * fy, pose.position.y + s * fx + c * fy});
      ++n;
    }
  return sum / n;
}

std::vector<NominalStep> SteppingSequence(const QuadrupedParams& q, const HeightMap& map, const BodyPath& path) {
  std::vector<NominalStep> steps;
  const double length = path.Length();
  int at_end = 0;
  for (int k = 0; at_end < 4 && k < 100000; ++k) {
    NominalStep st;
    st.index = k;
    st.leg = kGaitOrder[static_cast<size_t>(k % 4)];
    st.s = std::min(length, k * q.stride / 4.0);
    const double target = std::min(length, st.s + q.stride / 2.0);
    if (st.s >= length) ++at_end;  // the body has arrived: four more steps bring every foot to the end pose
    st.pose = path.PoseAt(st.s);
    st.pose.height = GroundUnderBody(q, map, st.pose) + q.standing_height;
    const Point hip = HipPosition(q, path.PoseAt(target), st.leg);
    const CellIndex c = map.CellOf(hip);
    st.nominal = {std::clamp(c.i, 0, map.width - 1), std::clamp(c.j, 0, map.height - 1)};
    steps.push_back(st);
  }
  return steps;
}

FootholdVerdict JudgeSurface(const QuadrupedParams& q, const HeightMap& map, CellIndex c, double ground, double reach) {
  FootholdVerdict v;
  const double z = map.Clamped(c.i, c.j);
  // plane fit z = a + b x + c y over (2r+1)² cells: slope from r = 1, roughness from r = 2
  auto fit = [&](int r, double* slope, double* rms) {
    double sz = 0, sxz = 0, syz = 0, sxx = 0;
    int n = 0;
    for (int dj = -r; dj <= r; ++dj)
      for (int di = -r; di <= r; ++di) {
        const double h = map.Clamped(c.i + di, c.j + dj);
        sz += h;
        sxz += di * h;
        syz += dj * h;
        sxx += di * di;
        ++n;
      }
    const double a = sz / n, bx = sxz / sxx, by = syz / sxx;
    double res = 0;
    for (int dj = -r; dj <= r; ++dj)
      for (int di = -r; di <= r; ++di) {
        const double e = map.Clamped(c.i + di, c.j + dj) - (a + bx * di + by * dj);
        res += e * e;
      }
    *slope = std::atan(std::hypot(bx, by) / map.cell_size) * 180.0 / std::numbers::pi;
    *rms = std::sqrt(res / n);
  };
  double unused = 0;
  fit(1, &v.slope_deg, &unused);
  fit(2, &unused, &v.roughness);
  v.edge_distance = 4.5;
  for (int dj = -4; dj <= 4; ++dj)
    for (int di = -4; di <= 4; ++di)
      if (std::abs(map.Clamped(c.i + di, c.j + dj) - z) >= 0.04) v.edge_distance = std::min(v.edge_distance, std::hypot(di, dj));
  v.reach = reach;
  v.vertical = z - ground;
  v.fall = v.vertical < -q.max_vertical;
  if (v.fall) v.reason = "fall: foot in a hole";
  else if (v.slope_deg > 20.0) v.reason = "slope";
  else if (v.roughness > 0.008) v.reason = "rough";
  else if (v.edge_distance <= 2.5) v.reason = "edge";
  else if (v.reach > q.max_reach) v.reason = "reach";
  else if (std::abs(v.vertical) > q.max_vertical) v.reason = "too high";
  v.bad = !v.reason.empty();
  v.score = v.slope_deg / 20.0 + v.roughness / 0.008 + 1.5 * std::max(0.0, (4.5 - v.edge_distance) / 3.0) +
            2.0 * std::max(0.0, std::abs(v.vertical) / q.max_vertical - 0.5) + 3.0 * std::max(0.0, v.reach - q.max_reach) / 0.05 +
            (v.bad ? 2.0 : 0.0) + (v.fall ? 10.0 : 0.0);
  return v;
}

FootholdVerdict JudgeFoothold(const QuadrupedParams& q, const HeightMap& map, const BodyPose& pose, int leg, CellIndex c) {
  const Point hip = HipPosition(q, pose, leg);
  const Point foot = map.CenterOf(c);
  return JudgeSurface(q, map, c, GroundUnderBody(q, map, pose), std::hypot(foot.x - hip.x, foot.y - hip.y));
}

namespace {
engine::Vec2 ToCells(const HeightMap& m, Point p) {
  return {static_cast<float>(p.x / m.cell_size), static_cast<float>(p.y / m.cell_size)};
}
}  // namespace

void DrawQuadruped(const QuadrupedParams& q, const HeightMap& map, const BodyPose& pose, const std::array<Point, 4>& feet,
                   const std::array<bool, 4>& bad, engine::DrawList* out) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  engine::Polygon body;
  for (const auto& [fx, fy] : {std::pair{0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}, {-0.5, -0.5}}) {
    const double x = fx * q.body_length, y = fy * q.body_width;
    body.points.push_back(ToCells(map, {pose.position.x + c * x - s * y, pose.position.y + s * x + c * y}));
  }
  body.fill = engine::PackRgba(60, 90, 160, 170);
  body.outline = engine::PackRgba(20, 30, 60);
  body.outline_width = 2.0f;
  out->polygons.push_back(body);
  // heading tick
  out->segments.push_back({ToCells(map, pose.position),
                           ToCells(map, {pose.position.x + c * q.body_length * 0.5, pose.position.y + s * q.body_length * 0.5}),
                           engine::PackRgba(255, 255, 255), 2.0f});
  const float foot_r = static_cast<float>(0.02 / map.cell_size);
  for (int leg = 0; leg < 4; ++leg) {
    out->segments.push_back({ToCells(map, HipPosition(q, pose, leg)), ToCells(map, feet[static_cast<size_t>(leg)]),
                             engine::PackRgba(30, 30, 30), 3.0f});
    out->discs.push_back({ToCells(map, feet[static_cast<size_t>(leg)]), foot_r,
                          bad[static_cast<size_t>(leg)] ? engine::palette::kDanger : engine::palette::kRobot,
                          engine::PackRgba(0, 0, 0), 1.0f});
  }
}

void DrawBodyPath(const HeightMap& map, const std::vector<Point>& path, uint32_t color, engine::DrawList* out) {
  engine::Polyline line;
  for (const Point& p : path) line.points.push_back(ToCells(map, p));
  line.color = color;
  line.width = 2.5f;
  out->polylines.push_back(std::move(line));
}

void DrawSearchArea(const QuadrupedParams& q, const NominalStep& step, const CellIndex* chosen, engine::DrawList* out) {
  const float r = static_cast<float>(q.search_radius);
  const float x0 = static_cast<float>(step.nominal.i) - r, y0 = static_cast<float>(step.nominal.j) - r;
  const float x1 = static_cast<float>(step.nominal.i) + r + 1, y1 = static_cast<float>(step.nominal.j) + r + 1;
  out->polylines.push_back({{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, engine::PackRgba(255, 220, 0), 1.5f, true});
  out->discs.push_back({{step.nominal.i + 0.5f, step.nominal.j + 0.5f}, 0.5f, engine::PackRgba(255, 255, 255, 200), 0, 0});
  if (chosen) out->discs.push_back({{chosen->i + 0.5f, chosen->j + 0.5f}, 0.8f, engine::PackRgba(255, 120, 0), engine::PackRgba(0, 0, 0), 1.0f});
}

}  // namespace apprentice::tasks::terrain
