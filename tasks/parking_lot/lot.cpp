#include "tasks/parking_lot/lot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace apprentice::tasks::parking {
namespace {

using engine::Json;
using engine::JsonCursor;
using engine::JsonFormatError;

constexpr double kPi = std::numbers::pi;

double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// orientation of c relative to ab: +1 left, −1 right, 0 collinear (with a relative tolerance)
int Orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double v = Cross(b - a, c - a);
  const double scale = 1e-12 * ((b - a).squaredNorm() + (c - a).squaredNorm() + 1e-300);
  if (v > scale) return 1;
  if (v < -scale) return -1;
  return 0;
}

bool OnSegment(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x(), b.x()) - 1e-12 <= p.x() && p.x() <= std::max(a.x(), b.x()) + 1e-12 &&
         std::min(a.y(), b.y()) - 1e-12 <= p.y() && p.y() <= std::max(a.y(), b.y()) + 1e-12;
}

std::array<Vec2, 2> BoundsOf(const std::vector<Vec2>& pts) {
  Vec2 lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
  Vec2 hi = -lo;
  for (const Vec2& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

std::string Where(const Vec2& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f)", p.x(), p.y());
  return buf;
}

}  // namespace

// ---- geometry ----

std::array<Vec2, 4> OrientedBox::Corners() const {
  const Vec2 f(std::cos(heading), std::sin(heading));
  const Vec2 l(-f.y(), f.x());
  const Vec2 hf = 0.5 * length * f, hl = 0.5 * width * l;
  return {center - hf - hl, center + hf - hl, center + hf + hl, center - hf + hl};
}

std::vector<Vec2> Obstacle::Outline() const {
  if (shape == Shape::kPolygon) return polygon;
  const auto c = box.Corners();
  return {c.begin(), c.end()};
}

double SignedArea2(const std::vector<Vec2>& polygon) {
  double a = 0.0;
  for (size_t i = 0, n = polygon.size(); i < n; ++i) a += Cross(polygon[i], polygon[(i + 1) % n]);
  return a;
}

bool SegmentsIntersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const int o1 = Orientation(a, b, c), o2 = Orientation(a, b, d);
  const int o3 = Orientation(c, d, a), o4 = Orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && OnSegment(a, b, c)) return true;
  if (o2 == 0 && OnSegment(a, b, d)) return true;
  if (o3 == 0 && OnSegment(c, d, a)) return true;
  if (o4 == 0 && OnSegment(c, d, b)) return true;
  return false;
}

bool IsSimplePolygon(const std::vector<Vec2>& polygon) {
  const size_t n = polygon.size();
  if (n < 3) return false;
  if (std::abs(SignedArea2(polygon)) < 1e-12) return false;
  for (size_t i = 0; i < n; ++i) {
    const Vec2 &a = polygon[i], &b = polygon[(i + 1) % n];
    if ((b - a).norm() < 1e-12) return false;
    for (size_t j = i + 1; j < n; ++j) {
      const Vec2 &c = polygon[j], &d = polygon[(j + 1) % n];
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      if (adjacent) {
        // adjacent edges share one vertex; they must not fold back onto each other
        const Vec2& shared = j == i + 1 ? b : a;
        const Vec2& p = j == i + 1 ? a : b;
        const Vec2& q = j == i + 1 ? d : c;
        if (Orientation(p, shared, q) == 0 && (p - shared).dot(q - shared) > 0) return false;
        continue;
      }
      if (SegmentsIntersect(a, b, c, d)) return false;
    }
  }
  return true;
}

bool PointInPolygon(const Vec2& p, const std::vector<Vec2>& polygon) {
  const size_t n = polygon.size();
  bool inside = false;
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 &a = polygon[i], &b = polygon[j];
    if (PointSegmentDistance(p, a, b) < 1e-12) return true;
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}

double PointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

double DistanceToOutline(const Vec2& p, const std::vector<Vec2>& polygon) {
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0, n = polygon.size(); i < n; ++i)
    d = std::min(d, PointSegmentDistance(p, polygon[i], polygon[(i + 1) % n]));
  return d;
}

bool PolygonsOverlap(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  // two simple polygons overlap iff an edge of one meets an edge of the other, or one contains
  // a vertex of the other (the containment cases)
  for (size_t i = 0, n = a.size(); i < n; ++i)
    for (size_t j = 0, m = b.size(); j < m; ++j)
      if (SegmentsIntersect(a[i], a[(i + 1) % n], b[j], b[(j + 1) % m])) return true;
  return PointInPolygon(a[0], b) || PointInPolygon(b[0], a);
}

double WrapAngle(double a) {
  a = std::fmod(a, 2 * kPi);
  if (a <= -kPi) a += 2 * kPi;
  if (a > kPi) a -= 2 * kPi;
  return a;
}

// ---- the lot ----

std::vector<double> Lot::PrincipalDirections() const {
  std::vector<double> dirs;
  auto add = [&](double a) {
    a = std::fmod(a, kPi);
    if (a < 0) a += kPi;
    if (a >= kPi - 1e-6) a = 0.0;
    for (double d : dirs)
      if (std::abs(d - a) < 1e-6) return;
    dirs.push_back(a);
  };
  for (const Lane& l : lanes) {
    const Vec2 d = l.to - l.from;
    if (d.norm() > 0) add(std::atan2(d.y(), d.x()));
  }
  if (dirs.empty() && boundary.size() >= 2) {
    const Vec2 d = boundary[1] - boundary[0];
    add(std::atan2(d.y(), d.x()));
    add(std::atan2(d.y(), d.x()) + kPi / 2);
  }
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

std::array<Vec2, 2> Lot::Bounds() const { return BoundsOf(boundary); }

Status Lot::Validate() const {
  // the limits first: everything below grows with them (IsSimplePolygon is quadratic in vertices)
  auto over = [](const std::string& what, size_t n, size_t limit) {
    return Error{what + ": " + std::to_string(n) + " is more than the limit of " + std::to_string(limit) +
                 " (docs/file-formats.md, Limits)"};
  };
  if (boundary.size() > LotLimits::kMaxBoundaryVertices)
    return over("boundary vertices", boundary.size(), LotLimits::kMaxBoundaryVertices);
  if (obstacles.size() > LotLimits::kMaxObstacles) return over("obstacles", obstacles.size(), LotLimits::kMaxObstacles);
  if (lanes.size() > LotLimits::kMaxLanes) return over("lanes", lanes.size(), LotLimits::kMaxLanes);
  if (goals.size() > LotLimits::kMaxGoals) return over("goal spots", goals.size(), LotLimits::kMaxGoals);
  for (size_t i = 0; i < obstacles.size(); ++i)
    if (obstacles[i].polygon.size() > LotLimits::kMaxPolygonVertices)
      return over("obstacle " + std::to_string(i) + " vertices", obstacles[i].polygon.size(),
                  LotLimits::kMaxPolygonVertices);
  if (boundary.size() >= 3) {
    const auto [lo, hi] = Bounds();
    if (!(hi.x() - lo.x() <= LotLimits::kMaxExtent && hi.y() - lo.y() <= LotLimits::kMaxExtent))
      return Error{"boundary: the lot spans " + Where(hi - lo) + " m, more than the limit of " +
                   std::to_string(static_cast<int>(LotLimits::kMaxExtent)) + " m a side (docs/file-formats.md, Limits)"};
  }
  if (boundary.size() < 3)
    return Error{"the lot is empty: its boundary needs at least 3 vertices (it has " +
                 std::to_string(boundary.size()) + ")"};
  for (const Vec2& p : boundary)
    if (!p.allFinite()) return Error{"boundary: a vertex is not finite"};
  if (std::abs(SignedArea2(boundary)) < 1e-9) return Error{"the lot is empty: its boundary encloses no area"};
  if (!IsSimplePolygon(boundary))
    return Error{"boundary: not a simple polygon (edges cross, repeat or fold back, or no area)"};
  if (!(car.length > 0 && car.width > 0 && car.min_turn_radius > 0 && std::isfinite(car.length) &&
        std::isfinite(car.width) && std::isfinite(car.min_turn_radius)))
    return Error{"car: length, width and min_turn_radius must be positive"};
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const Obstacle& o = obstacles[i];
    const std::string name = "obstacle " + std::to_string(i) + " (" + o.kind + ")";
    if (o.shape == Obstacle::Shape::kBox) {
      if (!(o.box.length > 0 && o.box.width > 0) || !o.box.center.allFinite() || !std::isfinite(o.box.heading))
        return Error{name + ": a box needs a finite centre and heading and positive length and width"};
    } else {
      for (const Vec2& p : o.polygon)
        if (!p.allFinite()) return Error{name + ": a vertex is not finite"};
      if (!IsSimplePolygon(o.polygon))
        return Error{name + ": not a simple polygon (at least 3 vertices, no crossing edges, some area)"};
    }
  }
  for (size_t i = 0; i < lanes.size(); ++i) {
    const Lane& l = lanes[i];
    if (!l.from.allFinite() || !l.to.allFinite() || (l.to - l.from).norm() < 1e-6)
      return Error{"lane " + std::to_string(i) + ": its two ends must be distinct finite points"};
    if (!(l.width > 0) || !std::isfinite(l.width))
      return Error{"lane " + std::to_string(i) + ": width must be positive"};
  }
  if (goals.empty()) return Error{"the lot has no goal spot (add at least one)"};

  CollisionChecker checker(*this, 0.0);  // exact checks only: no clearance field to build
  auto check_pose = [&](const Pose& p, const std::string& what) -> Status {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta))
      return Error{what + ": the pose is not finite"};
    if (!checker.InsideBoundary(p))
      return Error{what + " at " + Where(p.Position()) + " is off the lot: the car does not fit inside the boundary"};
    const int hit = checker.FirstOverlap(p);
    if (hit >= 0)
      return Error{what + " at " + Where(p.Position()) + " is inside obstacle " + std::to_string(hit) +
                   " (" + obstacles[static_cast<size_t>(hit)].kind + "): the car overlaps it"};
    return Status::Ok();
  };
  if (Status st = check_pose(start, "the start"); !st) return st;
  for (size_t i = 0; i < goals.size(); ++i) {
    const std::string what = "goal " + std::to_string(i) + (goals[i].name.empty() ? "" : " \"" + goals[i].name + "\"");
    if (Status st = check_pose(goals[i].pose, what); !st) return st;
  }
  return Status::Ok();
}

// ---- distance field ----

DistanceField::DistanceField(const Lot& lot, double resolution) : resolution_(resolution) {
  // no field for resolution 0 (At reads 0 everywhere, so IsFree takes the exact path), nor for a
  // lot Validate refuses (its extent bounds the cells)
  if (!(resolution > 0) || lot.boundary.size() < 3) return;
  const auto [lo, hi] = lot.Bounds();
  if (!(hi.x() - lo.x() <= LotLimits::kMaxExtent && hi.y() - lo.y() <= LotLimits::kMaxExtent)) return;
  origin_ = lo;
  columns_ = static_cast<int>(std::ceil((hi.x() - lo.x()) / resolution)) + 1;
  rows_ = static_cast<int>(std::ceil((hi.y() - lo.y()) / resolution)) + 1;
  values_.resize(static_cast<size_t>(columns_) * rows_);
  for (int j = 0; j < rows_; ++j)
    for (int i = 0; i < columns_; ++i)
      values_[static_cast<size_t>(j) * columns_ + i] = Exact(lot, origin_ + resolution * Vec2(i, j));
}

double DistanceField::Exact(const Lot& lot, const Vec2& p) {
  if (!PointInPolygon(p, lot.boundary)) return 0.0;
  double d = DistanceToOutline(p, lot.boundary);
  for (const Obstacle& o : lot.obstacles) {
    const std::vector<Vec2> outline = o.Outline();
    // an obstacle whose bounding box is farther than d cannot lower it (many small boxes stay cheap)
    const auto [olo, ohi] = BoundsOf(outline);
    const double dx = std::max({olo.x() - p.x(), 0.0, p.x() - ohi.x()}), dy = std::max({olo.y() - p.y(), 0.0, p.y() - ohi.y()});
    if (dx * dx + dy * dy > d * d) continue;
    if (PointInPolygon(p, outline)) return 0.0;
    d = std::min(d, DistanceToOutline(p, outline));
  }
  return d;
}

double DistanceField::At(const Vec2& p) const {
  if (values_.empty()) return 0.0;
  const double u = (p.x() - origin_.x()) / resolution_, v = (p.y() - origin_.y()) / resolution_;
  if (!(u >= 0 && v >= 0 && u <= columns_ - 1 && v <= rows_ - 1)) return 0.0;
  const int i = std::min(static_cast<int>(u), columns_ - 2), j = std::min(static_cast<int>(v), rows_ - 2);
  const double fu = u - i, fv = v - j;
  return (1 - fu) * (1 - fv) * Sample(i, j) + fu * (1 - fv) * Sample(i + 1, j) +
         (1 - fu) * fv * Sample(i, j + 1) + fu * fv * Sample(i + 1, j + 1);
}

// ---- collisions ----

CollisionChecker::CollisionChecker(const Lot& lot, double field_resolution)
    : lot_(lot), field_(lot, field_resolution) {
  for (const Obstacle& o : lot_.obstacles) {
    outlines_.push_back(o.Outline());
    aabbs_.push_back(BoundsOf(outlines_.back()));
  }
  half_diagonal_ = 0.5 * std::hypot(lot_.car.length, lot_.car.width);
  disc_offset_ = lot_.car.length / 3.0;
  disc_radius_ = 0.5 * std::hypot(lot_.car.length / 3.0, lot_.car.width);
}

bool CollisionChecker::InsideBoundary(const Pose& pose) const {
  const auto c = lot_.car.FootprintAt(pose).Corners();
  const std::vector<Vec2> box(c.begin(), c.end());
  for (const Vec2& p : box)
    if (!PointInPolygon(p, lot_.boundary)) return false;
  // corners inside: the box is inside unless a boundary edge cuts through it (concave boundary)
  const size_t n = lot_.boundary.size();
  for (size_t i = 0; i < n; ++i)
    for (size_t k = 0; k < 4; ++k)
      if (SegmentsIntersect(lot_.boundary[i], lot_.boundary[(i + 1) % n], box[k], box[(k + 1) % 4])) {
        // touching the boundary from inside counts as a collision, like touching an obstacle
        return false;
      }
  for (const Vec2& v : lot_.boundary)
    if (PointInPolygon(v, box)) return false;
  return true;
}

int CollisionChecker::FirstOverlap(const Pose& pose) const {
  const auto c = lot_.car.FootprintAt(pose).Corners();
  const std::vector<Vec2> box(c.begin(), c.end());
  const auto [lo, hi] = BoundsOf(box);
  for (size_t i = 0; i < outlines_.size(); ++i) {
    const auto& [olo, ohi] = aabbs_[i];
    if (olo.x() > hi.x() || olo.y() > hi.y() || ohi.x() < lo.x() || ohi.y() < lo.y()) continue;
    if (PolygonsOverlap(box, outlines_[i])) return static_cast<int>(i);
  }
  return -1;
}

bool CollisionChecker::IsFreeExact(const Pose& pose) const {
  return InsideBoundary(pose) && FirstOverlap(pose) < 0;
}

bool CollisionChecker::IsFree(const Pose& pose) const {
  // every footprint point is within half_diagonal_ of the centre, and d ≥ At − MaxError
  const double slack = field_.MaxError() + 1e-9;
  const double centre = field_.At(pose.Position());
  if (centre > half_diagonal_ + slack) return true;
  // three discs over the thirds of the footprint (each of the third's half diagonal) cover it:
  // all three clear means the footprint is clear (and inside the boundary)
  if (centre > disc_radius_ + slack) {
    const Vec2 f = disc_offset_ * Vec2(std::cos(pose.theta), std::sin(pose.theta));
    if (field_.At(pose.Position() + f) > disc_radius_ + slack && field_.At(pose.Position() - f) > disc_radius_ + slack)
      return true;
  }
  return IsFreeExact(pose);
}

// ---- files ----

namespace {

Vec2 PointFrom(const JsonCursor& j) {
  if (!j.raw().is_array() || j.raw().size() != 2) j.Fail("a point [x, y]");
  return {j.At(0).Number(), j.At(1).Number()};
}
Json PointJson(const Vec2& p) { return Json::array({p.x(), p.y()}); }

std::vector<Vec2> PolygonFrom(const JsonCursor& j, size_t min_vertices) {
  const size_t n = j.ArraySize();
  if (n < min_vertices) j.Fail("a polygon of at least " + std::to_string(min_vertices) + " points [x, y]");
  std::vector<Vec2> out;
  for (size_t i = 0; i < n; ++i) out.push_back(PointFrom(j.At(i)));
  return out;
}
Json PolygonJson(const std::vector<Vec2>& poly) {
  Json a = Json::array();
  for (const Vec2& p : poly) a.push_back(PointJson(p));
  return a;
}

}  // namespace

Pose PoseFromJson(const JsonCursor& j) {
  if (!j.raw().is_array() || j.raw().size() != 3) j.Fail("a pose [x, y, heading in radians]");
  return {j.At(0).Number(), j.At(1).Number(), j.At(2).Number(-100.0, 100.0)};
}
Json PoseToJson(const Pose& p) { return Json::array({p.x, p.y, p.theta}); }

Json LotToJson(const Lot& lot) {
  Json obstacles = Json::array();
  for (const Obstacle& o : lot.obstacles) {
    if (o.shape == Obstacle::Shape::kBox)
      obstacles.push_back(Json{{"kind", o.kind},
                               {"box", Json{{"center", PointJson(o.box.center)},
                                            {"heading", o.box.heading},
                                            {"length", o.box.length},
                                            {"width", o.box.width}}}});
    else
      obstacles.push_back(Json{{"kind", o.kind}, {"polygon", PolygonJson(o.polygon)}});
  }
  Json lanes = Json::array();
  for (const Lane& l : lot.lanes)
    lanes.push_back(Json{{"from", PointJson(l.from)}, {"to", PointJson(l.to)}, {"width", l.width}, {"two_way", l.two_way}});
  Json goals = Json::array();
  for (const GoalSpot& g : lot.goals) goals.push_back(Json{{"name", g.name}, {"pose", PoseToJson(g.pose)}});
  return Json{{"format", kLotFormat},
              {"version", kLotVersion},
              {"task", "parking_lot"},
              {"name", lot.name},
              {"description", lot.description},
              {"lot",
               Json{{"boundary", PolygonJson(lot.boundary)},
                    {"car", Json{{"length", lot.car.length}, {"width", lot.car.width}, {"min_turn_radius", lot.car.min_turn_radius}}},
                    {"start", PoseToJson(lot.start)},
                    {"goals", goals},
                    {"lanes", lanes},
                    {"obstacles", obstacles}}}};
}

Lot LotFromJson(const JsonCursor& root) {
  engine::CheckHeader(root, kLotFormat, kLotVersion);
  const JsonCursor task = root["task"];
  if (task.String() != "parking_lot") task.Fail("a parking-lot file (task \"parking_lot\")");
  Lot lot;
  if (auto n = root.Find("name")) lot.name = n->String();
  if (auto d = root.Find("description")) lot.description = d->String();
  const JsonCursor w = root["lot"];
  // counts checked before the elements are read (Validate repeats them for edited lots)
  auto at_most = [](const JsonCursor& array, size_t limit, const char* what) {
    if (array.ArraySize() > limit)
      throw JsonFormatError{array.pointer(), std::to_string(array.ArraySize()) + " " + what + ", more than the limit of " +
                                                 std::to_string(limit) + " (docs/file-formats.md, Limits)"};
  };
  at_most(w["boundary"], LotLimits::kMaxBoundaryVertices, "boundary vertices");
  lot.boundary = PolygonFrom(w["boundary"], 0);
  if (auto car = w.Find("car")) {
    lot.car.length = (*car)["length"].Number(0.5, 30.0);
    lot.car.width = (*car)["width"].Number(0.5, 10.0);
    lot.car.min_turn_radius = (*car)["min_turn_radius"].Number(0.5, 100.0);
  }
  lot.start = PoseFromJson(w["start"]);
  const JsonCursor goals = w["goals"];
  at_most(goals, LotLimits::kMaxGoals, "goal spots");
  for (size_t i = 0; i < goals.ArraySize(); ++i) {
    const JsonCursor g = goals.At(i);
    GoalSpot spot;
    if (auto n = g.Find("name")) spot.name = n->String();
    spot.pose = PoseFromJson(g["pose"]);
    lot.goals.push_back(spot);
  }
  if (auto lanes = w.Find("lanes")) {
    at_most(*lanes, LotLimits::kMaxLanes, "lanes");
    for (size_t i = 0; i < lanes->ArraySize(); ++i) {
      const JsonCursor l = lanes->At(i);
      Lane lane;
      lane.from = PointFrom(l["from"]);
      lane.to = PointFrom(l["to"]);
      lane.width = l["width"].Number(0.1, 100.0);
      if (auto t = l.Find("two_way")) lane.two_way = t->Bool();
      lot.lanes.push_back(lane);
    }
  }
  if (auto obstacles = w.Find("obstacles")) {
    at_most(*obstacles, LotLimits::kMaxObstacles, "obstacles");
    for (size_t i = 0; i < obstacles->ArraySize(); ++i) {
      const JsonCursor o = obstacles->At(i);
      Obstacle ob;
      if (auto k = o.Find("kind")) ob.kind = k->String();
      auto box = o.Find("box");
      auto poly = o.Find("polygon");
      if (box.has_value() == poly.has_value()) o.Fail("an obstacle with exactly one of \"box\" or \"polygon\"");
      if (box) {
        ob.shape = Obstacle::Shape::kBox;
        ob.box.center = PointFrom((*box)["center"]);
        ob.box.heading = (*box)["heading"].Number(-100.0, 100.0);
        ob.box.length = (*box)["length"].Number(1e-3, 1e4);
        ob.box.width = (*box)["width"].Number(1e-3, 1e4);
      } else {
        ob.shape = Obstacle::Shape::kPolygon;
        at_most(*poly, LotLimits::kMaxPolygonVertices, "polygon vertices");
        ob.polygon = PolygonFrom(*poly, 3);
        if (!IsSimplePolygon(ob.polygon)) poly->Fail("a simple polygon (no crossing edges, some area)");
      }
      lot.obstacles.push_back(std::move(ob));
    }
  }
  if (Status st = lot.Validate(); !st) throw JsonFormatError{w.pointer(), st.error().message};
  return lot;
}

Status SaveLot(const std::string& path, const Lot& lot) {
  if (Status st = lot.Validate(); !st) return Error{path + ": not saved: " + st.error().message};
  return engine::SaveJson(path, LotToJson(lot));
}

Result<Lot> LoadLot(const std::string& path) {
  Lot lot;
  Status st = engine::LoadJsonDocument(path, [&](const JsonCursor& root) { lot = LotFromJson(root); });
  if (!st) return st.error();
  return lot;
}

}  // namespace apprentice::tasks::parking
