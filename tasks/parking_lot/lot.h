#pragma once
// The parking-lot task's world model (after Abbeel, Dolgov, Ng & Thrun 2008): a boundary, obstacles
// (oriented rectangles and simple polygons: parked cars, islands, curbs), lane lines with driving
// directions (the lot's principal directions), a start pose and goal spots; validation with clear
// messages; versioned JSON files (engine/json_io.h); a clearance field precomputed on a grid; and
// exact collision checks of the car's footprint.
//
// Units: metres and radians; x to the east, y to the north, headings counter-clockwise from +x.
// A pose is the centre of the car's footprint and its heading.
//
// Needs nothing beyond engine/ (Box2D and OMPL live in car.h and planner.h).

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "engine/json_io.h"
#include "engine/result.h"

namespace apprentice::tasks::parking {

using Vec2 = Eigen::Vector2d;

/// A planar pose: the footprint's centre and heading (radians). Thread contract: a value.
struct Pose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
  Vec2 Position() const { return {x, y}; }
  bool operator==(const Pose&) const = default;
};

/// A rectangle of `length` along `heading` and `width` across it, centred at `center`.
/// Thread contract: a value.
struct OrientedBox {
  Vec2 center = Vec2::Zero();
  double heading = 0.0;
  double length = 1.0;
  double width = 1.0;
  /// Corners counter-clockwise, starting rear-right.
  std::array<Vec2, 4> Corners() const;
};

/// One obstacle: a box (kept as a box, so files stay editable) or a simple polygon.
/// Thread contract: a value.
struct Obstacle {
  enum class Shape { kBox, kPolygon };
  std::string kind = "car";  ///< free text for drawing: "car", "island", "curb", ...
  Shape shape = Shape::kBox;
  OrientedBox box;              ///< kBox
  std::vector<Vec2> polygon;    ///< kPolygon: vertices in order (either orientation), simple
  /// The outline as a polygon (a box's four corners).
  std::vector<Vec2> Outline() const;
};

/// A lane line from `from` to `to`; traffic drives from → to unless `two_way`. Its direction is one
/// of the lot's principal directions. Thread contract: a value.
struct Lane {
  Vec2 from = Vec2::Zero();
  Vec2 to = Vec2::Zero();
  double width = 6.0;   ///< a path point within width/2 of the line is "in the lane"
  bool two_way = false;
};

/// A parking spot to reach: the car's pose when parked. Thread contract: a value.
struct GoalSpot {
  std::string name;
  Pose pose;
};

/// The car as the planner and the simulator see it. Thread contract: a value.
struct CarShape {
  double length = 4.5;
  double width = 1.9;
  double min_turn_radius = 4.0;  ///< of the footprint's centre
  OrientedBox FootprintAt(const Pose& p) const { return {p.Position(), p.theta, length, width}; }
};

/// What a lot may hold (docs/file-formats.md, Limits). The clearance field costs cells × outline
/// vertices, so the extent and the counts are checked before anything is built from them; the
/// shipped lots use a tenth of each.
struct LotLimits {
  static constexpr double kMaxExtent = 500.0;          ///< metres, the boundary's width and height
  static constexpr size_t kMaxBoundaryVertices = 256;
  static constexpr size_t kMaxObstacles = 500;
  static constexpr size_t kMaxPolygonVertices = 64;   ///< per polygon obstacle
  static constexpr size_t kMaxLanes = 100;
  static constexpr size_t kMaxGoals = 32;
};

/// The editable lot. Thread contract: a value.
struct Lot {
  std::string name = "untitled";
  std::string description;
  std::vector<Vec2> boundary;   ///< simple polygon; the car must stay inside it
  std::vector<Obstacle> obstacles;
  std::vector<Lane> lanes;
  CarShape car;
  Pose start;
  std::vector<GoalSpot> goals;

  /// Angles in [0, π) of the lot's principal directions: the lanes' directions (merged within
  /// 1e-6); without lanes, the boundary's first edge and its perpendicular.
  std::vector<double> PrincipalDirections() const;
  /// The axis-aligned bounds of the boundary: {min, max}.
  std::array<Vec2, 2> Bounds() const;
  /// Everything a planner relies on; the message names the offending element.
  Status Validate() const;
};

// ---- geometry ----

/// Twice the signed area (positive when counter-clockwise).
double SignedArea2(const std::vector<Vec2>& polygon);
/// True when no two non-adjacent edges meet and no adjacent ones overlap (and ≥ 3 vertices).
bool IsSimplePolygon(const std::vector<Vec2>& polygon);
/// Point in a simple polygon (even-odd rule; points on an edge count as inside).
bool PointInPolygon(const Vec2& p, const std::vector<Vec2>& polygon);
/// Euclidean distance from p to the closed segment ab.
double PointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b);
/// True when the closed segments ab and cd share a point.
bool SegmentsIntersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);
/// Distance from p to the polygon's outline.
double DistanceToOutline(const Vec2& p, const std::vector<Vec2>& polygon);
/// Exact overlap test of two simple polygons (closed sets: touching counts as overlap).
bool PolygonsOverlap(const std::vector<Vec2>& a, const std::vector<Vec2>& b);
/// Wraps an angle to (−π, π].
double WrapAngle(double a);

// ---- clearance and collisions ----

/// The clearance d(p) = distance from p to the nearest obstacle or to the boundary (0 inside an
/// obstacle or outside the lot), sampled on a grid and read bilinearly. Because d is
/// 1-Lipschitz, a bilinear read is within MaxError() = resolution·√2 of the exact distance.
/// Thread contract: immutable after construction; const use is thread safe.
class DistanceField {
 public:
  DistanceField() = default;
  /// Samples the lot's clearance with cells of `resolution` metres (> 0) over its bounds.
  DistanceField(const Lot& lot, double resolution);
  /// Bilinear clearance at p (0 outside the grid).
  double At(const Vec2& p) const;
  /// The exact clearance at p (brute force over every edge; the slow reference).
  static double Exact(const Lot& lot, const Vec2& p);
  double MaxError() const { return resolution_ * 1.4142135623730951; }
  double resolution() const { return resolution_; }
  int columns() const { return columns_; }
  int rows() const { return rows_; }
  /// Sample (i, j) at origin + (i, j)·resolution.
  double Sample(int i, int j) const { return values_[static_cast<size_t>(j) * columns_ + i]; }
  Vec2 origin() const { return origin_; }

 private:
  Vec2 origin_ = Vec2::Zero();
  double resolution_ = 1.0;
  int columns_ = 0;
  int rows_ = 0;
  std::vector<double> values_;
};

/// Exact collision checks of the car's footprint against the lot, with a distance-field fast path
/// (a footprint whose centre clearance exceeds its half diagonal plus the field's error is free;
/// so is one whose three discs over its thirds are clear by their radius plus that error).
/// Thread contract: immutable after construction; const use is thread safe. Keeps a copy of the lot.
class CollisionChecker {
 public:
  CollisionChecker(const Lot& lot, double field_resolution = 0.2);
  /// True when the footprint at `pose` lies inside the boundary and touches no obstacle.
  bool IsFree(const Pose& pose) const;
  /// The same without the fast path (the reference the tests compare against).
  bool IsFreeExact(const Pose& pose) const;
  /// The index of an obstacle the footprint at `pose` overlaps, −1 if none.
  int FirstOverlap(const Pose& pose) const;
  /// True when the footprint at `pose` is entirely inside the boundary.
  bool InsideBoundary(const Pose& pose) const;
  const DistanceField& field() const { return field_; }
  const Lot& lot() const { return lot_; }

 private:
  Lot lot_;
  DistanceField field_;
  std::vector<std::vector<Vec2>> outlines_;
  std::vector<std::array<Vec2, 2>> aabbs_;
  double half_diagonal_ = 0.0;
  double disc_offset_ = 0.0;  // the fast path's three discs: centres at 0, ±offset along the heading
  double disc_radius_ = 0.0;
};

// ---- files ----

inline constexpr const char* kLotFormat = "apprentice.parking_lot";
inline constexpr int kLotVersion = 1;

engine::Json LotToJson(const Lot& lot);
/// Throws engine::JsonFormatError naming the JSON pointer (use inside LoadJsonDocument).
Lot LotFromJson(const engine::JsonCursor& root);
/// Validates, then writes atomically (the old file survives a failure).
Status SaveLot(const std::string& path, const Lot& lot);
/// Loads and validates; the message names the file, the JSON path and what was expected.
Result<Lot> LoadLot(const std::string& path);

/// Reads a pose [x, y, θ] (shared with the demonstration files).
Pose PoseFromJson(const engine::JsonCursor& j);
engine::Json PoseToJson(const Pose& p);

}  // namespace apprentice::tasks::parking
