#include "tasks/routes/graph.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/rng.h"

namespace apprentice::tasks::routes {

const char* RoadTypeName(RoadType t) {
  static const char* kNames[] = {"highway", "arterial", "street", "ramp"};
  return kNames[static_cast<int>(t)];
}

bool RoadTypeFromName(const std::string& name, RoadType* out) {
  for (int k = 0; k < kNumRoadTypes; ++k)
    if (name == RoadTypeName(static_cast<RoadType>(k))) return *out = static_cast<RoadType>(k), true;
  return false;
}

Status RoadGraph::Validate() const {
  const int n = static_cast<int>(nodes.size());
  for (size_t i = 0; i < nodes.size(); ++i)
    if (!std::isfinite(nodes[i].x) || !std::isfinite(nodes[i].y))
      return Error{"intersection " + std::to_string(i) + " is not at a finite place"};
  for (size_t i = 0; i < roads.size(); ++i) {
    const Road& r = roads[i];
    const std::string what = "road " + std::to_string(i);
    if (r.from < 0 || r.from >= n || r.to < 0 || r.to >= n)
      return Error{what + " joins an intersection that does not exist (0 … " + std::to_string(n - 1) + ")"};
    if (r.from == r.to) return Error{what + " starts and ends at intersection " + std::to_string(r.from)};
    if (!(r.length > 0.0) || !std::isfinite(r.length)) return Error{what + " has no positive length"};
    if (!(r.speed > 0.0) || !std::isfinite(r.speed)) return Error{what + " has no positive speed"};
    if (r.lanes < 1 || r.lanes > 8) return Error{what + ": lanes must be 1 … 8"};
    if (!(r.congestion >= 0.0 && r.congestion <= 0.9)) return Error{what + ": congestion must be 0 … 0.9"};
    if (!(r.rush_hour >= 0.0 && r.rush_hour <= 1.0)) return Error{what + ": rush-hour share must be 0 … 1"};
    if (r.accidents < 0 || r.accidents > 1000) return Error{what + ": accidents must be 0 … 1000"};
    if (r.shape.size() > kMaxShapePoints) return Error{what + ": more than " + std::to_string(kMaxShapePoints) + " shape points"};
    for (const Intersection& p : r.shape)
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) return Error{what + ": a shape point is not at a finite place"};
  }
  const int m = static_cast<int>(roads.size());
  for (const auto& [a, b] : banned_turns) {
    const std::string what = "banned turn " + std::to_string(a) + " → " + std::to_string(b);
    if (a < 0 || a >= m || b < 0 || b >= m) return Error{what + ": no such road"};
    if (roads[static_cast<size_t>(a)].to != roads[static_cast<size_t>(b)].from) return Error{what + ": the roads do not meet"};
  }
  return Status::Ok();
}

namespace {

// the road's heading where it starts (at_end false) or where it ends: along its shape's first or
// last piece
double Heading(const RoadGraph& g, int road, bool at_end) {
  const Road& r = g.roads[static_cast<size_t>(road)];
  const Intersection &from = g.nodes[static_cast<size_t>(r.from)], &to = g.nodes[static_cast<size_t>(r.to)];
  const Intersection a = r.shape.empty() || !at_end ? from : r.shape.back();
  const Intersection b = r.shape.empty() || at_end ? to : r.shape.front();
  return std::atan2(b.y - a.y, b.x - a.x);
}

}  // namespace

Turn TurnBetween(const RoadGraph& g, int a, int b) {
  double d = Heading(g, b, false) - Heading(g, a, true);
  while (d > std::numbers::pi) d -= 2 * std::numbers::pi;
  while (d < -std::numbers::pi) d += 2 * std::numbers::pi;
  const double deg = d * 180.0 / std::numbers::pi;
  if (std::abs(deg) <= 30.0) return Turn::kStraight;
  if (std::abs(deg) > 150.0) return Turn::kUTurn;
  return deg > 0 ? Turn::kLeft : Turn::kRight;
}

EdgeGraph BuildEdgeGraph(const RoadGraph& g) {
  const size_t n = g.nodes.size(), m = g.roads.size();
  std::vector<std::vector<int>> out_of(n);
  for (size_t r = 0; r < m; ++r) out_of[static_cast<size_t>(g.roads[r].from)].push_back(static_cast<int>(r));
  EdgeGraph e;
  e.offsets.reserve(m + 1);
  e.offsets.push_back(0);
  std::vector<std::pair<int, int>> banned = g.banned_turns;
  std::sort(banned.begin(), banned.end());
  for (size_t a = 0; a < m; ++a) {
    for (int b : out_of[static_cast<size_t>(g.roads[a].to)]) {
      if (std::binary_search(banned.begin(), banned.end(), std::pair<int, int>{static_cast<int>(a), b})) continue;
      e.target.push_back(b);
      e.turn.push_back(TurnBetween(g, static_cast<int>(a), b));
    }
    e.offsets.push_back(static_cast<int>(e.target.size()));
  }
  return e;
}

Status ValidateTrip(const RoadGraph& g, const Trip& t) {
  if (t.roads.size() < 2) return Error{"a trip needs at least two roads (an origin and a destination)"};
  if (t.roads.size() > kMaxTripRoads) return Error{"a trip of more than " + std::to_string(kMaxTripRoads) + " roads"};
  const int m = static_cast<int>(g.roads.size());
  for (size_t k = 0; k < t.roads.size(); ++k) {
    if (t.roads[k] < 0 || t.roads[k] >= m) return Error{"road " + std::to_string(t.roads[k]) + " does not exist"};
    if (k > 0 && g.roads[static_cast<size_t>(t.roads[k - 1])].to != g.roads[static_cast<size_t>(t.roads[k])].from)
      return Error{"roads " + std::to_string(t.roads[k - 1]) + " and " + std::to_string(t.roads[k]) + " do not meet"};
  }
  return Status::Ok();
}

double DrivenLength(const RoadGraph& g, const std::vector<int>& roads) {
  double s = 0.0;
  for (size_t k = 1; k < roads.size(); ++k) s += g.roads[static_cast<size_t>(roads[k])].length;
  return s;
}

namespace {

// Seeds a road's attributes: accidents, construction, congestion and rush-hour share, by type.
void SeedAttributes(Road* r, engine::Rng& rng) {
  const double u = rng.Uniform();
  r->accidents = u < 0.08 ? 1 + static_cast<int>(rng.UniformInt(3)) : 0;
  r->construction = rng.Uniform() < 0.04;
  const double base = r->type == RoadType::kArterial ? 0.35 : r->type == RoadType::kHighway ? 0.25 : 0.1;
  r->congestion = std::min(0.9, base * rng.Uniform());
  r->rush_hour = r->type == RoadType::kStreet ? 0.3 * rng.Uniform() : 0.3 + 0.5 * rng.Uniform();
}

struct Builder {
  RoadGraph* g;
  engine::Rng* rng;
  void Add(int a, int b, RoadType type, double speed, int lanes) {
    Road r;
    // speeds and lanes vary around their type's (so that time, type and lanes are separate features)
    r.from = a, r.to = b, r.type = type, r.speed = speed * (0.8 + 0.4 * rng->Uniform());
    r.lanes = lanes + (rng->Uniform() < (type == RoadType::kStreet ? 0.2 : 0.4) ? 1 : 0);
    const Intersection &p = g->nodes[static_cast<size_t>(a)], &q = g->nodes[static_cast<size_t>(b)];
    r.length = std::hypot(q.x - p.x, q.y - p.y);
    SeedAttributes(&r, *rng);
    g->roads.push_back(r);
  }
  // both directions, or one (forward when `dir` > 0, backward when < 0)
  void Line(int a, int b, RoadType type, double speed, int lanes, int dir) {
    if (dir >= 0) Add(a, b, type, speed, lanes);
    if (dir <= 0) Add(b, a, type, speed, lanes);
  }
};

}  // namespace

RoadGraph GenerateCity(const CityOptions& o) {
  RoadGraph g;
  g.name = "city-" + std::to_string(o.columns) + "x" + std::to_string(o.rows) + "-seed" + std::to_string(o.seed);
  engine::Rng rng(o.seed);
  Builder b{&g, &rng};
  const int C = std::max(2, o.columns), R = std::max(2, o.rows);
  auto node = [&](int i, int j) { return j * C + i; };
  for (int j = 0; j < R; ++j)
    for (int i = 0; i < C; ++i) g.nodes.push_back({i * o.block, j * o.block});
  const int every = std::max(1, o.arterial_every);
  // one direction per street line: 0 two-way, ±1 one-way
  auto direction = [&](int line) {
    if (line % every == 0 || rng.Uniform() >= o.one_way_share) return 0;
    return rng.Uniform() < 0.5 ? 1 : -1;
  };
  for (int j = 0; j < R; ++j) {  // east-west lines
    const bool arterial = j % every == 0;
    const int dir = direction(j);
    for (int i = 0; i + 1 < C; ++i)
      b.Line(node(i, j), node(i + 1, j), arterial ? RoadType::kArterial : RoadType::kStreet, arterial ? 16.7 : 11.1,
             arterial ? 2 : 1, dir);
  }
  for (int i = 0; i < C; ++i) {  // north-south lines
    const bool arterial = i % every == 0;
    const int dir = direction(i + R);
    for (int j = 0; j + 1 < R; ++j)
      b.Line(node(i, j), node(i, j + 1), arterial ? RoadType::kArterial : RoadType::kStreet, arterial ? 16.7 : 11.1,
             arterial ? 2 : 1, dir);
  }
  if (o.ring) {
    // a ring highway one block outside the grid, with a junction facing every arterial's end,
    // joined to it by a ramp each way
    const double lo = -o.block, hx = C * o.block, hy = R * o.block;
    std::vector<int> ring;
    std::vector<std::pair<int, int>> ramps;  // ring node, grid node
    auto add = [&](double x, double y) {
      g.nodes.push_back({x, y});
      ring.push_back(static_cast<int>(g.nodes.size()) - 1);
    };
    add(lo, lo);
    for (int i = 0; i < C; ++i)
      if (i % every == 0) add(i * o.block, lo), ramps.push_back({ring.back(), node(i, 0)});
    add(hx, lo);
    for (int j = 0; j < R; ++j)
      if (j % every == 0) add(hx, j * o.block), ramps.push_back({ring.back(), node(C - 1, j)});
    add(hx, hy);
    for (int i = C - 1; i >= 0; --i)
      if (i % every == 0) add(i * o.block, hy), ramps.push_back({ring.back(), node(i, R - 1)});
    add(lo, hy);
    for (int j = R - 1; j >= 0; --j)
      if (j % every == 0) add(lo, j * o.block), ramps.push_back({ring.back(), node(0, j)});
    for (size_t k = 0; k < ring.size(); ++k) b.Line(ring[k], ring[(k + 1) % ring.size()], RoadType::kHighway, 27.8, 3, 0);
    for (const auto& [r, n] : ramps) b.Line(r, n, RoadType::kRamp, 13.9, 1, 0);
  }
  return g;
}

}  // namespace apprentice::tasks::routes
