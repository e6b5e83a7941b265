#include "tasks/terrain/planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>

namespace apprentice::tasks::terrain {
namespace {
constexpr int kDa[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDb[8] = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr int kNoHeading = 8;  // the start state, before any move

double TurnAngle(int h0, int h1) {
  if (h0 == kNoHeading) return 0.0;
  int d = std::abs(h0 - h1) % 8;
  if (d > 4) d = 8 - d;
  return d * std::numbers::pi / 4.0;
}
}  // namespace

std::vector<double> CellCosts(const BodyGrid& grid, const Eigen::VectorXd& w, const std::vector<double>* loss,
                              double floor) {
  const Eigen::VectorXd c = grid.phi.transpose() * w.head(kNumFootFeatures);
  std::vector<double> out(static_cast<size_t>(c.size()));
  for (Eigen::Index k = 0; k < c.size(); ++k)
    out[static_cast<size_t>(k)] = std::max(floor, c[k] - (loss ? (*loss)[static_cast<size_t>(k)] : 0.0));
  return out;
}

Result<BodyPlan> PlanBodyPath(const BodyGrid& g, const std::vector<double>& cost, double turn_cost, int start,
                              int goal, bool use_heuristic) {
  const int n = g.width * g.height;
  if (static_cast<int>(cost.size()) != n) return Error{"body planner: one cost per lattice cell expected"};
  if (start < 0 || start >= n || goal < 0 || goal >= n) return Error{"body planner: start or goal off the lattice"};
  if (!(turn_cost >= 0)) return Error{"body planner: turn cost must be >= 0"};
  double min_cost = std::numeric_limits<double>::infinity();
  for (double c : cost) {
    if (!(c > 0) || !std::isfinite(c)) return Error{"body planner: cell costs must be positive and finite"};
    min_cost = std::min(min_cost, c);
  }
  const int ga = goal % g.width, gb = goal / g.width;
  auto heuristic = [&](int cell) {
    if (!use_heuristic) return 0.0;
    const int da = std::abs(cell % g.width - ga), db = std::abs(cell / g.width - gb);
    return g.spacing * min_cost * (std::max(da, db) + (std::numbers::sqrt2 - 1.0) * std::min(da, db));
  };
  const int states = n * 9;
  std::vector<double> dist(static_cast<size_t>(states), std::numeric_limits<double>::infinity());
  std::vector<int> parent(static_cast<size_t>(states), -1);
  std::vector<uint8_t> closed(static_cast<size_t>(states), 0);
  using Entry = std::pair<double, int>;  // (f, state); ties by state id: deterministic
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const int s0 = start * 9 + kNoHeading;
  dist[static_cast<size_t>(s0)] = 0;
  open.push({heuristic(start), s0});
  BodyPlan plan;
  int found = -1;
  while (!open.empty()) {
    const auto [f, s] = open.top();
    open.pop();
    if (closed[static_cast<size_t>(s)]) continue;
    closed[static_cast<size_t>(s)] = 1;
    ++plan.expanded;
    const int cell = s / 9, heading = s % 9;
    if (cell == goal) {
      found = s;
      break;
    }
    const int a = cell % g.width, b = cell / g.width;
    for (int h = 0; h < 8; ++h) {
      const int na = a + kDa[h], nb = b + kDb[h];
      if (!g.Inside(na, nb)) continue;
      const int nc = g.Index(na, nb);
      const double len = g.spacing * ((h % 2) ? std::numbers::sqrt2 : 1.0);
      const double nd = dist[static_cast<size_t>(s)] + len * cost[static_cast<size_t>(nc)] + turn_cost * TurnAngle(heading, h);
      const int ns = nc * 9 + h;
      if (nd < dist[static_cast<size_t>(ns)]) {
        dist[static_cast<size_t>(ns)] = nd;
        parent[static_cast<size_t>(ns)] = s;
        open.push({nd + heuristic(nc), ns});
      }
    }
  }
  if (found < 0) return Error{"body planner: the goal is unreachable"};
  plan.cost = dist[static_cast<size_t>(found)];
  for (int s = found; s >= 0; s = parent[static_cast<size_t>(s)]) plan.path.push_back(s / 9);
  std::reverse(plan.path.begin(), plan.path.end());
  return plan;
}

double PathCost(const BodyGrid& g, const std::vector<double>& cost, double turn_cost, const LatticePath& path) {
  double total = 0;
  int heading = kNoHeading;
  for (size_t k = 1; k < path.size(); ++k) {
    const int da = path[k] % g.width - path[k - 1] % g.width, db = path[k] / g.width - path[k - 1] / g.width;
    int h = 0;
    while (h < 8 && !(kDa[h] == da && kDb[h] == db)) ++h;
    if (h == 8) return std::numeric_limits<double>::infinity();  // not an 8-neighbour move
    total += g.spacing * std::hypot(da, db) * cost[static_cast<size_t>(path[k])] + turn_cost * TurnAngle(heading, h);
    heading = h;
  }
  return total;
}

}  // namespace apprentice::tasks::terrain
