// Road graphs and trips as versioned JSON (docs/routes.md, "Files"): every bad value is refused
// with the file, the JSON pointer and what was expected; saves are atomic (engine/json_io.h).

#include "engine/json_io.h"
#include "tasks/routes/graph.h"

namespace apprentice::tasks::routes {

using engine::Json;
using engine::JsonCursor;
using engine::JsonFormatError;

namespace {

Json GraphToJson(const RoadGraph& g) {
  Json nodes = Json::array();
  for (const Intersection& n : g.nodes) nodes.push_back(Json::array({n.x, n.y}));
  Json roads = Json::array();
  for (const Road& r : g.roads) {
    roads.push_back(Json{{"from", r.from},
                         {"to", r.to},
                         {"type", RoadTypeName(r.type)},
                         {"length", r.length},
                         {"speed", r.speed},
                         {"lanes", r.lanes},
                         {"accidents", r.accidents},
                         {"construction", r.construction},
                         {"congestion", r.congestion},
                         {"rush_hour", r.rush_hour}});
    if (!r.shape.empty()) {
      Json shape = Json::array();
      for (const Intersection& p : r.shape) shape.push_back(Json::array({p.x, p.y}));
      roads.back()["shape"] = std::move(shape);
    }
  }
  Json out{{"format", kGraphFormat}, {"version", kGraphVersion}, {"name", g.name}, {"intersections", nodes}, {"roads", roads}};
  if (!g.banned_turns.empty()) {
    Json banned = Json::array();
    for (const auto& [a, b] : g.banned_turns) banned.push_back(Json::array({a, b}));
    out["banned_turns"] = std::move(banned);
  }
  return out;
}

RoadGraph GraphFromJson(const JsonCursor& root) {
  engine::CheckHeader(root, kGraphFormat, kGraphVersion);
  RoadGraph g;
  g.name = root["name"].String();
  const JsonCursor nodes = root["intersections"];
  const size_t n = nodes.ArraySizeAtMost(kMaxNodes, "intersections");
  for (size_t i = 0; i < n; ++i) {
    const JsonCursor p = nodes.At(i);
    if (p.ArraySize() != 2) p.Fail("[x, y] in metres");
    g.nodes.push_back({p.At(0).Number(-1e8, 1e8), p.At(1).Number(-1e8, 1e8)});
  }
  const JsonCursor roads = root["roads"];
  const size_t m = roads.ArraySizeAtMost(kMaxRoads, "roads");
  const int64_t last = static_cast<int64_t>(n) - 1;
  for (size_t i = 0; i < m; ++i) {
    const JsonCursor j = roads.At(i);
    Road r;
    if (last < 0) j.Fail("no roads in a graph without intersections");
    r.from = static_cast<int>(j["from"].Int(0, last));
    r.to = static_cast<int>(j["to"].Int(0, last));
    if (r.from == r.to) j["to"].Fail("an intersection other than \"from\"");
    if (!RoadTypeFromName(j["type"].String(), &r.type)) j["type"].Fail("highway, arterial, street or ramp");
    r.length = j["length"].Number(1e-3, 1e7);
    r.speed = j["speed"].Number(0.1, 200.0);
    r.lanes = static_cast<int>(j["lanes"].Int(1, 8));
    r.accidents = static_cast<int>(j["accidents"].Int(0, 1000));
    r.construction = j["construction"].Bool();
    r.congestion = j["congestion"].Number(0.0, 0.9);
    r.rush_hour = j["rush_hour"].Number(0.0, 1.0);
    if (const std::optional<JsonCursor> shape = j.Find("shape")) {
      const size_t k = shape->ArraySizeAtMost(kMaxShapePoints, "shape points");
      for (size_t i = 0; i < k; ++i) {
        const JsonCursor p = shape->At(i);
        if (p.ArraySize() != 2) p.Fail("[x, y] in metres");
        r.shape.push_back({p.At(0).Number(-1e8, 1e8), p.At(1).Number(-1e8, 1e8)});
      }
    }
    g.roads.push_back(std::move(r));
  }
  if (const std::optional<JsonCursor> banned = root.Find("banned_turns")) {
    const size_t k = banned->ArraySizeAtMost(kMaxBannedTurns, "banned turns");
    for (size_t i = 0; i < k; ++i) {
      const JsonCursor t = banned->At(i);
      if (t.ArraySize() != 2) t.Fail("[road, road]: a turn from the first road onto the second");
      const int a = static_cast<int>(t.At(0).Int(0, static_cast<int64_t>(m) - 1)), b = static_cast<int>(t.At(1).Int(0, static_cast<int64_t>(m) - 1));
      if (g.roads[static_cast<size_t>(a)].to != g.roads[static_cast<size_t>(b)].from) t.Fail("two roads that meet (the first's end is the second's start)");
      g.banned_turns.push_back({a, b});
    }
  }
  if (Status s = g.Validate(); !s) throw JsonFormatError{root.pointer(), s.error().message};
  return g;
}

}  // namespace

Result<RoadGraph> LoadGraph(const std::string& path) {
  RoadGraph g;
  if (Status st = engine::LoadJsonDocument(path, [&](const JsonCursor& root) { g = GraphFromJson(root); }); !st)
    return st.error();
  return g;
}

Status SaveGraph(const std::string& path, const RoadGraph& g) {
  if (Status st = g.Validate(); !st) return Error{path + ": not saved: " + st.error().message};
  return engine::SaveJson(path, GraphToJson(g));
}

Result<std::vector<Trip>> LoadTrips(const std::string& path, const RoadGraph& g) {
  std::vector<Trip> trips;
  Status st = engine::LoadJsonDocument(path, [&](const JsonCursor& root) {
    engine::CheckHeader(root, kTripsFormat, kTripsVersion);
    const JsonCursor list = root["trips"];
    const size_t n = list.ArraySizeAtMost(kMaxTrips, "trips");
    for (size_t i = 0; i < n; ++i) {
      const JsonCursor j = list.At(i);
      Trip t;
      t.driver = j["driver"].String();
      const JsonCursor roads = j["roads"];
      const size_t k = roads.ArraySizeAtMost(kMaxTripRoads, "roads");
      for (size_t r = 0; r < k; ++r)
        t.roads.push_back(static_cast<int>(roads.At(r).Int(0, static_cast<int64_t>(g.roads.size()) - 1)));
      if (Status s = ValidateTrip(g, t); !s) throw JsonFormatError{roads.pointer(), s.error().message + " in " + g.name};
      trips.push_back(std::move(t));
    }
  });
  if (!st) return st.error();
  return trips;
}

Status SaveTrips(const std::string& path, const std::vector<Trip>& trips, const std::string& graph_name) {
  Json list = Json::array();
  for (const Trip& t : trips) list.push_back(Json{{"driver", t.driver}, {"roads", t.roads}});
  return engine::SaveJson(path, Json{{"format", kTripsFormat}, {"version", kTripsVersion}, {"graph", graph_name}, {"trips", list}});
}

}  // namespace apprentice::tasks::routes
