#pragma once
// Planning in a lot under a cost that is a weighted sum of the path features (features.h):
// OMPL 1.5.2's Reeds–Shepp state space, BIT* (og::BITstar(si, "kBITstar")), an asymmetric custom
// OptimizationObjective (reverse driving makes A→B cost differ from B→A), exact footprint
// collision checks with the distance-field fast path, and clearance from the precomputed field.
//
// Deterministic mode: ompl::RNG::setSeed before anything is built, and a counting termination
// condition (iterations of the planner's loop) instead of a clock, so a plan is bit-identical
// across runs and processes. Timed mode adds a wall-clock budget (always respected).
//
// The edge cost sees features inside one Reeds–Shepp edge; cusps and curvature jumps at the
// junction of two edges are invisible to it. The returned path's features are computed by
// FeatureMap over the whole path (the same code as for demonstrations), and a shortcut pass
// replaces a run of edges by one Reeds–Shepp curve whenever that is collision-free and lowers
// the whole-path cost.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>

#include "engine/result.h"
#include "tasks/parking_lot/features.h"
#include "tasks/parking_lot/lot.h"

namespace apprentice::tasks::parking {

/// Planning budget and sampling. Thread contract: a value.
struct PlannerOptions {
  int iterations = 1500;        ///< BIT* iterations (the counting termination condition); > 0
  int extra_budgets = 3;        ///< without an exact solution, go on for up to this many more budgets
  double time_limit = 0.0;      ///< > 0: also stop after this many seconds (not deterministic)
  uint32_t seed = 1;            ///< OMPL's global seed, set before anything is built; > 0
  double sample_step = 0.25;    ///< metres between feature samples along an edge; > 0
  double check_step = 0.1;      ///< metres between collision checks along an edge; > 0
  bool shortcut = true;         ///< the whole-path-cost shortcut pass
  int goal = 0;                 ///< which goal spot of the lot
};

/// Why a plan came back without a path. kOk carries a path.
enum class PlanStatus { kOk, kNoPath, kInvalidInput };

/// A planned path with its features. Thread contract: a value.
struct PlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  std::string message;           ///< empty on success; otherwise one line saying what happened
  Path path;                     ///< samples every ≤ sample_step metres, start to goal
  Eigen::VectorXd features;      ///< FeatureMap::Compute(path)
  double cost = 0.0;             ///< c·features, the whole-path cost
  int iterations = 0;            ///< planner iterations used
  double seconds = 0.0;          ///< wall time of the call
  int shortcuts = 0;             ///< edges removed by the shortcut pass
};

/// The planner of one lot. Thread contract: not thread safe, and planning sets OMPL's process-wide
/// seed, so one Plan call at a time per process. The lot is copied.
class LotPlanner {
 public:
  /// Builds the collision checker and the distance field (resolution in metres).
  explicit LotPlanner(const Lot& lot, double field_resolution = 0.2);
  ~LotPlanner();
  LotPlanner(const LotPlanner&) = delete;  // features_ points into checker_
  LotPlanner& operator=(const LotPlanner&) = delete;

  /// A path from the lot's start to goal `options.goal` minimising c·φ(path) (every c_k ≥ 0,
  /// c_length > 0). Invalid input (a wrong-size or negative weight, a bad option, an invalid lot)
  /// returns an Error; an unreachable goal returns status kNoPath with a message.
  Result<PlanResult> Plan(const Eigen::VectorXd& cost_weights, const PlannerOptions& options) const;

  /// The Reeds–Shepp curve from a to b sampled every ≤ step metres (both ends included; the
  /// reverse flags from the curve's segments).
  Path ReedsSheppCurve(const Pose& a, const Pose& b, double step) const;
  /// True when every sample of `path` (and every ≤ check_step between) is collision-free.
  bool PathIsFree(const Path& path) const;

  const Lot& lot() const { return lot_; }
  const CollisionChecker& checker() const { return checker_; }
  const FeatureMap& features() const { return features_; }

 private:
  Lot lot_;
  CollisionChecker checker_;
  FeatureMap features_;
};

}  // namespace apprentice::tasks::parking
