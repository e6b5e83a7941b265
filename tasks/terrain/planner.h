#pragma once
// The quadruped's body planner: A* over (lattice cell, heading) on a BodyGrid, 8-connected moves,
// edge cost = length · cost_per_metre(destination) + turn_cost · |turn| (radians). Costs must be
// positive; the heuristic (octile distance × the cheapest cost per metre) is then admissible and
// consistent, so A* returns an optimal path (checked against Dijkstra in the tests).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/result.h"
#include "tasks/terrain/features.h"

namespace apprentice::tasks::terrain {

/// What the planner returns. Thread contract: a value.
struct BodyPlan {
  LatticePath path;
  double cost = 0.0;
  int64_t expanded = 0;  ///< states taken off the open list
};

/// Plans from `start` to `goal` (lattice cells). `cost_per_metre` has one positive entry per
/// lattice cell; `turn_cost` ≥ 0 per radian. `use_heuristic` false gives Dijkstra. Fails when the
/// goal is unreachable or the inputs are bad.
Result<BodyPlan> PlanBodyPath(const BodyGrid& grid, const std::vector<double>& cost_per_metre, double turn_cost,
                              int start, int goal, bool use_heuristic = true);

/// The cost of a given path under the same model (for hinges and tests).
double PathCost(const BodyGrid& grid, const std::vector<double>& cost_per_metre, double turn_cost,
                const LatticePath& path);

/// Per-cell cost per metre under weights w (kNumWeights): max(floor, w·φ_b − loss(cell)).
std::vector<double> CellCosts(const BodyGrid& grid, const Eigen::VectorXd& w, const std::vector<double>* loss = nullptr,
                              double floor = 1e-3);

}  // namespace apprentice::tasks::terrain
