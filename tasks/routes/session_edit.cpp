// Drawing the road graph by hand (session.h, docs/routes.md "Drawing a city"): E switches the
// pointer from demonstrating trips to editing the map; a click on empty ground places an
// intersection, a drag from an intersection to another (or to empty ground, which places one)
// builds a road, two-way unless one-way is chosen; a click on a road selects it, and keys set its
// type, speed and lanes, make it one-way or two-way, or delete it. Every edit is one undo step.
// Roads are appended, so the trips stay valid; deleting a road drops the trips that drive it.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "tasks/routes/session.h"

namespace apprentice::tasks::routes {
namespace {

using engine::Vec2;

constexpr double kUnit = 10.0;          // metres per world unit (session_draw.cpp)
constexpr double kNodeReach = 25.0;     // metres: a click this near an intersection takes it
constexpr double kRoadReach = 15.0;     // metres: … this near a road selects it
constexpr uint32_t kSelectedColor = 0xff20c0ff;  // amber
constexpr uint32_t kPreviewColor = 0xc0404040;

Vec2 Metres(Vec2 world) { return {static_cast<float>(world.x * kUnit), static_cast<float>(world.y * kUnit)}; }
Vec2 W(double x, double y) { return {static_cast<float>(x / kUnit), static_cast<float>(y / kUnit)}; }

double SegmentDistance(const Intersection& a, const Intersection& b, Vec2 p) {
  const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
  const double t = l2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(a.x + t * dx - p.x, a.y + t * dy - p.y);
}

double DefaultKmh(RoadType t) {
  switch (t) {
    case RoadType::kHighway: return 100;
    case RoadType::kArterial: return 60;
    case RoadType::kRamp: return 50;
    default: return 40;
  }
}

}  // namespace

int RoutesTask::NodeWithin(Vec2 metres, double reach) const {
  const int n = NearestNode(metres);
  if (n < 0) return -1;
  const Intersection& p = doc_.graph.nodes[static_cast<size_t>(n)];
  return std::hypot(p.x - metres.x, p.y - metres.y) <= reach ? n : -1;
}

int RoutesTask::NearestRoad(Vec2 metres, double reach) const {
  int best = -1;
  double d = reach;
  for (size_t r = 0; r < doc_.graph.roads.size(); ++r) {
    const Road& road = doc_.graph.roads[r];
    const double e = SegmentDistance(doc_.graph.nodes[static_cast<size_t>(road.from)], doc_.graph.nodes[static_cast<size_t>(road.to)], metres);
    if (e <= d) d = e, best = static_cast<int>(r);
  }
  return best;
}

int RoutesTask::TwinOf(int road) const {
  const Road& r = doc_.graph.roads[static_cast<size_t>(road)];
  for (size_t k = 0; k < doc_.graph.roads.size(); ++k)
    if (doc_.graph.roads[k].from == r.to && doc_.graph.roads[k].to == r.from) return static_cast<int>(k);
  return -1;
}

void RoutesTask::SetDrawing(bool on) {
  if (demo_start_ >= 0) (void)FinishTrip(false);
  ClearScene();
  drawing_ = on, drag_from_ = -1, drag_to_.reset(), selected_road_ = -1;
  Say(on ? "drawing the map: click places an intersection, drag joins two, click a road to set it (E: demonstrate)"
         : "demonstrating: click an origin and waypoints (E: draw the map)");
}

Status RoutesTask::AddIntersection(double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y) || std::abs(x) > 1e8 || std::abs(y) > 1e8)
    return Error{"an intersection must be within 10⁸ m of the origin"};
  if (doc_.graph.nodes.size() >= kMaxNodes) return Error{"the graph has " + std::to_string(kMaxNodes) + " intersections, the most a file holds"};
  ClearScene();
  Doc before = doc_;
  doc_.graph.nodes.push_back({x, y});
  char label[96];
  std::snprintf(label, sizeof label, "place intersection %zu at (%.0f, %.0f) m", doc_.graph.nodes.size() - 1, x, y);
  Commit(std::move(before), label, true, false);
  return Status::Ok();
}

Status RoutesTask::AddRoad(int from, int to, bool one_way) {
  const RoadGraph& g = doc_.graph;
  const int n = static_cast<int>(g.nodes.size());
  if (from < 0 || from >= n || to < 0 || to >= n) return Error{"a road joins two intersections that exist"};
  if (from == to) return Error{"a road joins two different intersections"};
  for (const Road& r : g.roads)
    if (r.from == from && r.to == to) return Error{"intersections " + std::to_string(from) + " and " + std::to_string(to) + " are joined already"};
  if (g.roads.size() + 2 > kMaxRoads) return Error{"the graph has the most roads a file holds"};
  const Intersection &a = g.nodes[static_cast<size_t>(from)], &b = g.nodes[static_cast<size_t>(to)];
  Road r;
  r.from = from, r.to = to, r.type = draw_type_, r.speed = draw_kmh_ / 3.6, r.lanes = draw_lanes_;
  r.length = std::max(1.0, std::hypot(b.x - a.x, b.y - a.y));
  ClearScene();
  Doc before = doc_;
  doc_.graph.roads.push_back(r);
  const bool back = !one_way && TwinOf(static_cast<int>(doc_.graph.roads.size()) - 1) < 0;
  if (back) std::swap(r.from, r.to), doc_.graph.roads.push_back(r);
  selected_road_ = static_cast<int>(doc_.graph.roads.size()) - (back ? 2 : 1);
  char label[128];
  std::snprintf(label, sizeof label, "build a %s %s %d → %d (%.0f km/h, %d lane%s)", back ? "two-way" : "one-way",
                RoadTypeName(r.type), from, to, draw_kmh_, r.lanes, r.lanes > 1 ? "s" : "");
  Commit(std::move(before), label, true, false);
  return Status::Ok();
}

Status RoutesTask::SetRoad(int road, std::optional<RoadType> type, std::optional<double> kmh, std::optional<int> lanes) {
  if (road < 0 || road >= static_cast<int>(doc_.graph.roads.size())) return Error{"no road " + std::to_string(road)};
  if (kmh && !(*kmh >= 5.0 && *kmh <= 200.0)) return Error{"a road's speed is 5 … 200 km/h"};
  if (lanes && (*lanes < 1 || *lanes > 8)) return Error{"a road has 1 … 8 lanes"};
  ClearScene();
  Doc before = doc_;
  const int twin = TwinOf(road);
  for (int k : {road, twin}) {
    if (k < 0) continue;
    Road& r = doc_.graph.roads[static_cast<size_t>(k)];
    if (type) r.type = *type;
    if (kmh) r.speed = *kmh / 3.6;
    if (lanes) r.lanes = *lanes;
  }
  const Road& r = doc_.graph.roads[static_cast<size_t>(road)];
  draw_type_ = r.type, draw_kmh_ = std::round(r.speed * 3.6), draw_lanes_ = r.lanes;  // the next road's too
  selected_road_ = road;
  char label[128];
  std::snprintf(label, sizeof label, "road %d%s: %s, %.0f km/h, %d lane%s", road, twin >= 0 ? " (both ways)" : "",
                RoadTypeName(r.type), r.speed * 3.6, r.lanes, r.lanes > 1 ? "s" : "");
  Commit(std::move(before), label, true, false);
  return Status::Ok();
}

Status RoutesTask::DeleteRoads(std::vector<int> roads, const std::string& label) {
  const size_t m = doc_.graph.roads.size();
  std::vector<int> index(m, 0);
  for (int r : roads) {
    if (r < 0 || r >= static_cast<int>(m)) return Error{"no road " + std::to_string(r)};
    index[static_cast<size_t>(r)] = -1;
  }
  ClearScene();
  Doc before = doc_;
  std::vector<Road> kept;
  for (size_t r = 0; r < m; ++r)
    if (index[r] >= 0) index[r] = static_cast<int>(kept.size()), kept.push_back(doc_.graph.roads[r]);
  doc_.graph.roads = std::move(kept);
  std::vector<std::pair<int, int>> banned;  // turn restrictions keep their roads' new numbers
  for (const auto& [a, b] : doc_.graph.banned_turns)
    if (index[static_cast<size_t>(a)] >= 0 && index[static_cast<size_t>(b)] >= 0) banned.push_back({index[static_cast<size_t>(a)], index[static_cast<size_t>(b)]});
  doc_.graph.banned_turns = std::move(banned);
  // trips keep their roads' new numbers; a trip that drives a deleted road goes with it
  std::vector<Trip> trips;
  for (Trip& t : doc_.trips) {
    bool gone = false;
    for (int& r : t.roads) gone |= (r = index[static_cast<size_t>(r)]) < 0;
    if (!gone) trips.push_back(std::move(t));
  }
  const size_t dropped = doc_.trips.size() - trips.size();
  const bool trips_changed = dropped > 0 || !doc_.trips.empty();
  doc_.trips = std::move(trips);
  selected_road_ = -1;
  Commit(std::move(before), label + (dropped ? " and " + std::to_string(dropped) + " trip(s) on it" : ""), true, trips_changed);
  return Status::Ok();
}

Status RoutesTask::ToggleOneWay(int road) {
  if (road < 0 || road >= static_cast<int>(doc_.graph.roads.size())) return Error{"no road " + std::to_string(road)};
  const int twin = TwinOf(road);
  if (twin >= 0) return DeleteRoads({twin}, "make road " + std::to_string(road) + " one-way");
  ClearScene();
  Doc before = doc_;
  Road r = doc_.graph.roads[static_cast<size_t>(road)];
  std::swap(r.from, r.to);
  std::reverse(r.shape.begin(), r.shape.end());
  doc_.graph.roads.push_back(r);
  selected_road_ = road;
  Commit(std::move(before), "make road " + std::to_string(road) + " two-way", true, false);
  return Status::Ok();
}

// ---- the pointer and keys while drawing ----

void RoutesTask::EditPointerDown(Vec2 world) {
  const Vec2 p = Metres(world);
  drag_from_ = NodeWithin(p, kNodeReach), drag_to_.reset();
  drag_road_ = drag_from_ < 0 ? NearestRoad(p, kRoadReach) : -1;
}

void RoutesTask::EditPointerDrag(Vec2 world) {
  if (drag_from_ >= 0) drag_to_ = Metres(world);
}

void RoutesTask::EditPointerUp(Vec2 world) {
  const Vec2 p = Metres(world);
  const int from = drag_from_;
  const bool dragged = drag_to_.has_value();
  drag_from_ = -1, drag_to_.reset();
  Status s = Status::Ok();
  if (from >= 0) {
    const Intersection& a = doc_.graph.nodes[static_cast<size_t>(from)];
    if (!dragged || std::hypot(a.x - p.x, a.y - p.y) <= kNodeReach) return Say("intersection " + std::to_string(from) + ": drag from it to build a road");
    int to = NodeWithin(p, kNodeReach);
    if (to < 0) {
      // a road into empty ground places its far intersection too: two undo steps, as two edits
      if (s = AddIntersection(p.x, p.y); !s) return Say(s.error().message, true);
      to = static_cast<int>(doc_.graph.nodes.size()) - 1;
    }
    s = AddRoad(from, to, draw_one_way_);
  } else if (drag_road_ >= 0) {
    selected_road_ = drag_road_;
    const Road& r = doc_.graph.roads[static_cast<size_t>(drag_road_)];
    char text[160];
    std::snprintf(text, sizeof text, "road %d: %s, %.0f km/h, %d lane(s), %s · T type · ↑↓ speed · ←→ lanes · O one-way · Delete",
                  drag_road_, RoadTypeName(r.type), r.speed * 3.6, r.lanes, TwinOf(drag_road_) >= 0 ? "two-way" : "one-way");
    Say(text);
  } else {
    s = AddIntersection(p.x, p.y);
  }
  if (!s) Say(s.error().message, true);
}

void RoutesTask::EditKeys(const KeyInput& keys) {
  using namespace engine::keys;
  const int r = selected_road_;
  if (r < 0 || r >= static_cast<int>(doc_.graph.roads.size())) {
    if (keys.Pressed('O')) draw_one_way_ = !draw_one_way_, Say(draw_one_way_ ? "new roads one-way" : "new roads two-way");
    return;
  }
  const Road& road = doc_.graph.roads[static_cast<size_t>(r)];
  Status s = Status::Ok();
  if (keys.Pressed('T')) {
    // street → arterial → highway → ramp → street
    const RoadType t = road.type == RoadType::kStreet    ? RoadType::kArterial
                       : road.type == RoadType::kArterial ? RoadType::kHighway
                       : road.type == RoadType::kHighway  ? RoadType::kRamp
                                                          : RoadType::kStreet;
    s = SetRoad(r, t, DefaultKmh(t), std::nullopt);
  } else if (keys.Pressed(kUp) || keys.Pressed(kDown)) {
    const double kmh = std::clamp(std::round(road.speed * 3.6 / 10) * 10 + (keys.Pressed(kUp) ? 10 : -10), 10.0, 200.0);
    s = SetRoad(r, std::nullopt, kmh, std::nullopt);
  } else if (keys.Pressed(kRight) || keys.Pressed(kLeft)) {
    s = SetRoad(r, std::nullopt, std::nullopt, std::clamp(road.lanes + (keys.Pressed(kRight) ? 1 : -1), 1, 8));
  } else if (keys.Pressed('O')) {
    s = ToggleOneWay(r);
  } else if (keys.Pressed(kDelete) || keys.Pressed(kBackspace)) {
    std::vector<int> both = {r};
    if (const int twin = TwinOf(r); twin >= 0) both.push_back(twin);
    s = DeleteRoads(both, "delete road " + std::to_string(r));
  } else if (keys.Pressed(kEscape)) {
    selected_road_ = -1;
  }
  if (!s) Say(s.error().message, true);
}

void RoutesTask::DrawEditing(engine::DrawList* out) const {
  const RoadGraph& g = doc_.graph;
  if (selected_road_ >= 0 && selected_road_ < static_cast<int>(g.roads.size())) {
    const Road& r = g.roads[static_cast<size_t>(selected_road_)];
    const Intersection &a = g.nodes[static_cast<size_t>(r.from)], &b = g.nodes[static_cast<size_t>(r.to)];
    out->segments.push_back({W(a.x, a.y), W(b.x, b.y), kSelectedColor, 9.0f});
    char label[96];
    std::snprintf(label, sizeof label, "%s %.0f km/h ×%d", RoadTypeName(r.type), r.speed * 3.6, r.lanes);
    out->texts.push_back({W((a.x + b.x) / 2, (a.y + b.y) / 2 + 30), label, 0xff000000, 1.1f, true});
  }
  if (drag_from_ >= 0 && drag_to_) {
    const Intersection& a = g.nodes[static_cast<size_t>(drag_from_)];
    out->segments.push_back({W(a.x, a.y), W(drag_to_->x, drag_to_->y), kPreviewColor, 4.0f});
  }
  if (g.nodes.empty()) {
    // a blank map says what to do where the first click goes
    out->texts.push_back({W(0, 0), "click to place an intersection, drag between two to build a road", 0xff404040, 1.2f, true});
    return;
  }
  // intersections larger while drawing: they are what a click takes
  for (const Intersection& n : g.nodes) out->discs.push_back({W(n.x, n.y), static_cast<float>(12.0 / kUnit), 0xffffffff, 0xff404040, 1.5f});
}

}  // namespace apprentice::tasks::routes
