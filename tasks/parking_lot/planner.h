#pragma once
// Planning in a lot under a cost that is a weighted sum of the path features (features.h), by one of
// two searches (PlannerOptions::algorithm): the hybrid A* lattice search of hybrid_astar.h, or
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
#include <vector>

#include "engine/result.h"
#include "tasks/parking_lot/features.h"
#include "tasks/parking_lot/lot.h"

namespace apprentice::tasks::parking {

/// Which search plans a path: OMPL's BIT* on Reeds–Shepp edges, or the hybrid A* lattice search
/// (hybrid_astar.h).
enum class PlannerAlgorithm { kBitStar, kHybridAStar };

/// "bitstar" or "hybrid-astar".
const char* PlannerAlgorithmName(PlannerAlgorithm a);
/// Parses "bitstar" / "hybrid-astar"; an Error names the accepted words.
Result<PlannerAlgorithm> ParsePlannerAlgorithm(const std::string& name);

/// The hybrid A* search's lattice and budget (README "Hybrid A*" says why these values).
/// Thread contract: a value.
struct HybridAStarOptions {
  double cell = 1.0;            ///< closed-set cell size (m); > 0
  int heading_bins = 36;        ///< closed-set heading bins (36: 10°); ≥ 8
  double step = 1.5;            ///< arc length of one motion primitive (m); > 0
  int steers = 5;               ///< curvatures per direction, evenly in [−1/ρ, 1/ρ]; odd, ≥ 3
  int expansions = 5000;        ///< node expansions (the deterministic budget); > 0
  double analytic_radius = 12;  ///< try the Reeds–Shepp shot to the goal at every expansion this close (m)
  int analytic_every = 8;       ///< … and at every this many expansions farther away; > 0
  int smooth_window = 24;       ///< shortcut pass: the farthest waypoint tried ahead; ≥ 2
  /// the heuristic's Reeds–Shepp term is computed where the grid term is below this (m); farther
  /// away only the grid term (cheaper, and still a lower bound); +∞: everywhere
  double rs_heuristic_radius = 1e9;
};

/// Planning budget and sampling. Thread contract: a value.
struct PlannerOptions {
  PlannerAlgorithm algorithm = PlannerAlgorithm::kHybridAStar;  ///< README "Comparison": why the default
  HybridAStarOptions lattice;   ///< hybrid A* only
  int iterations = 1500;        ///< BIT* only: iterations (the counting termination condition); > 0
  int extra_budgets = 3;        ///< without an exact solution (hybrid A*: any path), up to this many more budgets
  double time_limit = 0.0;      ///< > 0: also stop after this many seconds (not deterministic)
  uint32_t seed = 1;            ///< OMPL's global seed, set before anything is built; > 0
  double sample_step = 0.25;    ///< metres between feature samples along an edge; > 0
  double check_step = 0.1;      ///< metres between collision checks along an edge; > 0
  bool shortcut = true;         ///< the whole-path-cost shortcut pass (both planners)
  int goal = 0;                 ///< which goal spot of the lot
  /// Hybrid A* only: the spot may be parked either way round, nose first (the goal pose) or rear
  /// first (the goal pose turned by π), as a driver parks (and as the workbench's "reached the
  /// goal" check counts it). Off: nose first only, the goal pose exactly. BIT* ignores it.
  bool either_end = false;
  /// Maximum Margin Planning's loss-augmented planning: minimise c·φ − loss_weight·loss(path)
  /// (the plan prefers to leave the demonstration). nullptr: no loss. Must outlive the call.
  const DemonstrationLoss* loss = nullptr;
  double loss_weight = 0.0;     ///< ≥ 0 and below c_length, so every step's cost stays positive
};

/// Why a plan came back without a path. kOk carries a path.
enum class PlanStatus { kOk, kNoPath, kInvalidInput };

/// A planned path with its features. Thread contract: a value.
struct PlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  std::string message;           ///< empty on success; otherwise one line saying what happened
  Path path;                     ///< samples every ≤ sample_step metres, start to goal
  Eigen::VectorXd features;      ///< FeatureMap::Compute(path)
  double cost = 0.0;             ///< c·features − loss_weight·loss, the whole-path cost
  double loss = 0.0;             ///< options.loss->Compute(path) when a loss was given, else 0
  int iterations = 0;            ///< planner iterations used (BIT* loop iterations, hybrid-A* expansions)
  double seconds = 0.0;          ///< wall time of the call
  int shortcuts = 0;             ///< edges removed by the shortcut pass
  double search_cost = 0.0;      ///< hybrid A*: the search's own cost of its path (Σ edge costs), before smoothing
};

class CentreDistanceGrid;

/// Reeds–Shepp curves of one turning radius (OMPL's ReedsSheppStateSpace, used for the curve
/// only). Thread contract: not thread safe (keeps scratch states).
class ReedsSheppCurves {
 public:
  explicit ReedsSheppCurves(double rho);
  ~ReedsSheppCurves();
  ReedsSheppCurves(const ReedsSheppCurves&) = delete;
  ReedsSheppCurves& operator=(const ReedsSheppCurves&) = delete;
  /// The shortest curve from a to b sampled every ≤ step metres (both ends; b exact), each sample
  /// flagged reverse when its step lies on a reverse segment.
  Path Sample(const Pose& a, const Pose& b, double step) const;
  /// Its length (m): the non-holonomic distance without obstacles.
  double Length(const Pose& a, const Pose& b) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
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
  /// True when every sample of `path` and the midpoint of every step is collision-free.
  bool PathIsFree(const Path& path) const;
  /// The 2-D distance from every point to goal `goal` for the car's centre (hybrid_astar.h),
  /// computed on first use and kept.
  const CentreDistanceGrid& GoalDistance(int goal) const;

  const Lot& lot() const { return lot_; }
  const CollisionChecker& checker() const { return checker_; }
  const FeatureMap& features() const { return features_; }

 private:
  Lot lot_;
  CollisionChecker checker_;
  FeatureMap features_;
  mutable std::vector<std::shared_ptr<const CentreDistanceGrid>> goal_distance_;
};

}  // namespace apprentice::tasks::parking
