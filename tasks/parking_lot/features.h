#pragma once
// Features of a driven or planned path (tasks/parking_lot/README.md documents every one): the same
// code turns a demonstration's recorded poses and a planner's sampled path into one vector φ.
//
// A path is a polyline of poses; sample i ≥ 1 says whether the car moved from sample i−1 to i in
// reverse. Each step's arc length is recovered exactly for circular arcs (chord·(Δθ/2)/sin(Δθ/2)),
// its curvature is Δθ/s, and the integrands are read at the step's midpoint.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tasks/parking_lot/lot.h"

namespace apprentice::tasks::parking {

/// One sample of a path. Thread contract: a value.
struct PathSample {
  Pose pose;
  bool reverse = false;  ///< the car reached this sample from the previous one in reverse
};
using Path = std::vector<PathSample>;

/// Feature indices.
enum Feature : int {
  kLength = 0,
  kReverseLength,
  kCusps,
  kCurvature,
  kCurvatureChange,
  kProximity,
  kMisalignment,
  kAgainstLane,
  kNumFeatures
};

/// "length", "reverse_length", "cusps", "curvature", "curvature_change", "obstacle_proximity",
/// "misalignment", "against_lane".
const std::vector<std::string>& FeatureNames();

/// Fixed normalisers of a lot (README "Features"): raw feature k is divided by scale[k].
struct FeatureScales {
  double length = 1.0;      ///< L_ref = width + height of the lot's bounds (m)
  double cusps = 10.0;      ///< cusps per 10
  double radius = 4.0;      ///< ρ, the car's minimum turning radius (m)
  double clearance0 = 2.0;  ///< d₀: clearance below which the proximity potential is positive (m)
};

/// What the features need to know about a lot. Thread contract: immutable after construction;
/// const use is thread safe. Keeps a copy of what it needs and a pointer to `field`, which must
/// outlive it.
class FeatureMap {
 public:
  FeatureMap(const Lot& lot, const DistanceField& field);

  /// φ(path), normalised (Feature order). A path of fewer than two samples has φ = 0.
  Eigen::VectorXd Compute(const Path& path) const;
  /// The raw (unnormalised) values: metres, counts, 1/m, …
  Eigen::VectorXd Raw(const Path& path) const;
  /// Raw → normalised.
  Eigen::VectorXd Normalise(const Eigen::VectorXd& raw) const;

  /// Footprint clearance estimate at a pose: min over rear, centre and front axis points of the
  /// distance field, minus half the car's width (may be negative).
  double Clearance(const Pose& pose) const;
  /// The proximity potential max(0, 1 − c/d₀)² of a clearance c.
  double ProximityPotential(double clearance) const;
  /// min over principal directions φ_k of sin²(θ − φ_k).
  double Misalignment(double theta) const;
  /// max(0, −cos(travel − lane direction)) for the one-way lane whose line is nearest and within
  /// half its width; 0 outside one-way lanes. `travel` = θ, or θ + π when reversing.
  double AgainstLane(const Vec2& p, double travel) const;

  const FeatureScales& scales() const { return scales_; }

 private:
  std::vector<double> directions_;
  std::vector<Lane> lanes_;
  CarShape car_;
  const DistanceField* field_;
  FeatureScales scales_;
};

/// Maximum Margin Planning's loss of a path against one demonstrated path: the length of the
/// path's steps whose midpoint lies farther than `distance` from the demonstrated polyline,
/// normalised by L_ref like the length feature — a 9th, "loss", feature computed step by step the
/// way FeatureMap computes the others. "Near the demonstration" is precomputed on the distance
/// field's grid (a step is near when its midpoint's nearest node is within `distance`).
/// Thread contract: immutable after construction.
class DemonstrationLoss {
 public:
  DemonstrationLoss() = default;
  /// `demo` is the demonstrated path (≥ 1 sample); `map`'s field sets the grid.
  DemonstrationLoss(const FeatureMap& map, const DistanceField& field, const Path& demo, double distance = 1.5);
  /// The normalised loss of a path (0 for a path that never leaves the demonstration's band).
  double Compute(const Path& path) const;
  /// True when the point is within `distance` of the demonstration (as the grid sees it).
  bool Near(const Vec2& p) const;
  double distance() const { return distance_; }

 private:
  Vec2 origin_ = Vec2::Zero();
  double resolution_ = 1.0;
  int columns_ = 0, rows_ = 0;
  double length_scale_ = 1.0;
  double distance_ = 1.5;
  std::vector<char> near_;
};

}  // namespace apprentice::tasks::parking
