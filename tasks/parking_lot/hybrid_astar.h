#pragma once
// Hybrid A* in a lot (after Dolgov, Thrun, Montemerlo & Diebel 2010, the planner of Abbeel, Dolgov,
// Ng & Thrun 2008): A* over continuous poses (x, y, θ) and the driving direction, with a
// discretised closed set, motion primitives (forward and reverse arcs of one arc length at a few
// curvatures up to full lock), an analytic Reeds–Shepp shot to the goal, and a shortcut pass.
//
// The edge cost is the same weighted-feature cost as the BIT* objective — c · φ of the primitive's
// samples — plus what happens at the junction with the parent edge, which the lattice can see and
// BIT*'s edges cannot: a cusp when the direction flips, and the curvature jump. Each node stores
// the direction and curvature of the edge that reached it, so the sum of edge costs along a path
// is exactly c · φ(path) of the whole-path FeatureMap (the tests check this).
//
// Heuristic: c_length / L_ref · max(Reeds–Shepp length without obstacles, the centre's 2-D
// obstacle distance of CentreDistanceGrid). Every feature is ≥ 0 and every weight ≥ 0, so any
// path costs at least c_length · its length / L_ref; the Reeds–Shepp length is a lower bound on
// any drivable path's length (primitives turn no tighter than ρ); the grid term is a lower bound
// on the centre's path length up to its discretisation (see CentreDistanceGrid).
//
// Deterministic: no randomness; ties in the open list go to the lower node index. Budget: node
// expansions (deterministic) and an optional wall-clock limit, both always respected. A goal the
// centre cannot reach at all is reported at once (kNoPath); an exhausted open list also gives
// kNoPath, saying every reachable lattice cell was searched.

#include <Eigen/Core>
#include <vector>

#include "engine/result.h"
#include "tasks/parking_lot/planner.h"

namespace apprentice::tasks::parking {

/// The 2-D shortest distance from every grid node to one goal for the car's centre, over the
/// nodes where the centre may be (clearance > W/2 − resolution/√2: every pose the car fits in has
/// its nearest node among them), 8-connected, by Dijkstra. The distance read at a point is scaled
/// and shifted to a lower bound of the continuous distance: octile / 1.0824 (the largest ratio of
/// the octile to the Euclidean distance) minus two node diagonals for the ends. In open space this
/// is a lower bound; along a passage a few nodes wide it can exceed the true distance by a
/// fraction of a node, which costs hybrid A* optimality there, never correctness.
/// Infinite distance means unreachable: no continuous path of the centre keeps W/2 clear, so no
/// path of the car exists (a certain answer, not an estimate). Thread contract: immutable after
/// construction.
class CentreDistanceGrid {
 public:
  /// Dijkstra from the goal's centre over the planner's distance field's nodes.
  CentreDistanceGrid(const LotPlanner& planner, const Pose& goal);
  /// The lower bound (m) at p; +∞ when no node near p reaches the goal.
  double LowerBound(const Vec2& p) const;
  /// True when the centre cannot get from p to the goal at all.
  bool Unreachable(const Vec2& p) const;
  /// The raw octile distance at node (i, j) (+∞ when unreachable or blocked).
  double NodeDistance(int i, int j) const { return dist_[static_cast<size_t>(j) * columns_ + i]; }

 private:
  int Nearest(const Vec2& p) const;
  Vec2 origin_;
  double resolution_ = 1.0;
  int columns_ = 0, rows_ = 0;
  std::vector<double> dist_;
};

/// A path from the lot's start to goal `options.goal` minimising c · φ(path), by hybrid A*
/// (options.lattice) and the whole-path shortcut pass (options.shortcut). The same contract and
/// result as LotPlanner::Plan (which calls this when options.algorithm is kHybridAStar); `c` and
/// the options are already checked. result.iterations = expansions used.
Result<PlanResult> PlanHybridAStar(const LotPlanner& planner, const Eigen::VectorXd& c,
                                   const PlannerOptions& options);

}  // namespace apprentice::tasks::parking
