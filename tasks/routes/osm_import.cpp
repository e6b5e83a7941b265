// OpenStreetMap XML into the road graph (docs/routes.md, "OpenStreetMap"), read with libosmium
// (Debian's libosmium2-dev, header-only; its headers stay in this one file). Ways with a
// highway=* tag of a drivable kind become roads: the type from the tag, the speed from maxspeed
// (km/h, "mph", else the type's default), lanes per direction from lanes / lanes:forward /
// lanes:backward, one or two directions from oneway (motorways, their links and roundabouts are
// one-way unless tagged otherwise). A way is cut into roads at its ends and at every node another
// way (or the way itself, again) passes through; the road's length is the polyline's. Places are
// projected onto metres around the extract's mean latitude (equirectangular, exact enough for a
// city). Accidents, construction, congestion and rush-hour shares have no OSM data: they stay 0.

#include <osmium/handler.hpp>
#include <osmium/io/reader.hpp>
#include <osmium/io/xml_input.hpp>
#include <osmium/visitor.hpp>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <unordered_map>

#include "engine/file_io.h"
#include "tasks/routes/graph.h"

namespace apprentice::tasks::routes {
namespace {

struct HighwayKind {
  const char* tag;
  RoadType type;
  double kmh;  // default free-flow speed
  int lanes;   // default lanes per direction
  bool oneway;  // implied oneway=yes
};

// The drivable highway=* values (wiki.openstreetmap.org/wiki/Key:highway); footways, cycleways,
// tracks, paths, steps, construction and proposed roads are left out.
constexpr HighwayKind kKinds[] = {
    {"motorway", RoadType::kHighway, 100, 2, true},       {"trunk", RoadType::kHighway, 80, 2, false},
    {"primary", RoadType::kArterial, 60, 2, false},       {"secondary", RoadType::kArterial, 50, 1, false},
    {"tertiary", RoadType::kArterial, 50, 1, false},      {"unclassified", RoadType::kStreet, 40, 1, false},
    {"residential", RoadType::kStreet, 30, 1, false},     {"living_street", RoadType::kStreet, 10, 1, false},
    {"service", RoadType::kStreet, 20, 1, false},         {"road", RoadType::kStreet, 30, 1, false},
    {"motorway_link", RoadType::kRamp, 60, 1, true},      {"trunk_link", RoadType::kRamp, 50, 1, false},
    {"primary_link", RoadType::kRamp, 40, 1, false},      {"secondary_link", RoadType::kRamp, 40, 1, false},
    {"tertiary_link", RoadType::kRamp, 30, 1, false},
};

const HighwayKind* KindOf(const char* highway) {
  if (!highway) return nullptr;
  for (const HighwayKind& k : kKinds)
    if (std::strcmp(k.tag, highway) == 0) return &k;
  return nullptr;
}

// "50", "50 km/h", "30 mph"; anything else ("none", "DE:urban", "signals") gives 0: the default
double MaxSpeedKmh(const char* v) {
  if (!v) return 0.0;
  char* end = nullptr;
  const double x = std::strtod(v, &end);
  if (end == v || !(x > 0.0 && x < 400.0)) return 0.0;
  while (*end == ' ') ++end;
  return std::strcmp(end, "mph") == 0 ? x * 1.609344 : (*end == '\0' || std::strcmp(end, "km/h") == 0 ? x : 0.0);
}

int LanesTag(const char* v) {
  if (!v) return 0;
  const int n = std::atoi(v);
  return n >= 1 && n <= 16 ? n : 0;
}

struct WayRecord {
  std::vector<osmium::object_id_type> nodes;
  const HighwayKind* kind;
  double speed;  // m/s
  int lanes_forward, lanes_backward;
  bool forward, backward;
  osmium::object_id_type id;
};

class Collector : public osmium::handler::Handler {
 public:
  std::unordered_map<osmium::object_id_type, osmium::Location> places;
  std::vector<WayRecord> ways;
  size_t all_ways = 0;

  void node(const osmium::Node& n) {
    if (n.location().valid()) places[n.id()] = n.location();
  }

  void way(const osmium::Way& w) {
    ++all_ways;
    const osmium::TagList& tags = w.tags();
    const HighwayKind* kind = KindOf(tags.get_value_by_key("highway"));
    if (!kind || w.nodes().size() < 2) return;
    WayRecord r{{}, kind, 0.0, 1, 1, true, true, w.id()};
    for (const osmium::NodeRef& ref : w.nodes()) r.nodes.push_back(ref.ref());
    const double kmh = MaxSpeedKmh(tags.get_value_by_key("maxspeed"));
    r.speed = (kmh > 0.0 ? kmh : kind->kmh) / 3.6;
    const char* oneway = tags.get_value_by_key("oneway", "");
    const char* junction = tags.get_value_by_key("junction", "");
    const bool implied = kind->oneway || std::strcmp(junction, "roundabout") == 0;
    if (std::strcmp(oneway, "yes") == 0 || std::strcmp(oneway, "true") == 0 || std::strcmp(oneway, "1") == 0 ||
        (implied && std::strcmp(oneway, "no") != 0))
      r.backward = false;
    else if (std::strcmp(oneway, "-1") == 0 || std::strcmp(oneway, "reverse") == 0)
      r.forward = false;
    // lanes counts both directions on a two-way road
    const int total = LanesTag(tags.get_value_by_key("lanes"));
    const int both = r.forward && r.backward ? 2 : 1;
    const int each = total ? std::max(1, total / both) : kind->lanes;
    const int fwd = LanesTag(tags.get_value_by_key("lanes:forward")), bwd = LanesTag(tags.get_value_by_key("lanes:backward"));
    r.lanes_forward = std::min(8, fwd ? fwd : each);
    r.lanes_backward = std::min(8, bwd ? bwd : each);
    ways.push_back(std::move(r));
  }
};

// The graph from the collected ways: intersections at way ends and shared nodes, roads between them.
Result<RoadGraph> BuildGraph(const Collector& c, const std::string& path) {
  // how many times each node is passed (twice or more: an intersection); nodes outside the
  // extract cut their way there
  std::unordered_map<osmium::object_id_type, int> uses;
  for (const WayRecord& w : c.ways)
    for (size_t k = 0; k < w.nodes.size(); ++k) {
      const int ends = k == 0 || k + 1 == w.nodes.size() ? 2 : 1;
      uses[w.nodes[k]] += ends;
    }
  double lat0 = 0.0, lon0 = 0.0;
  size_t placed = 0;
  for (const auto& [id, n] : uses) {
    const auto it = c.places.find(id);
    if (it == c.places.end()) continue;
    lat0 += it->second.lat(), lon0 += it->second.lon(), ++placed;
  }
  if (placed == 0) return Error{path + ": no roads: no way with a drivable highway=* tag and nodes in the file (" +
                                std::to_string(c.all_ways) + " way(s) read)"};
  lat0 /= static_cast<double>(placed), lon0 /= static_cast<double>(placed);
  constexpr double kEarth = 6371008.8;  // mean radius, m
  const double kx = kEarth * std::cos(lat0 * std::numbers::pi / 180.0) * std::numbers::pi / 180.0;
  const double ky = kEarth * std::numbers::pi / 180.0;
  auto metres = [&](const osmium::Location& l) { return Intersection{(l.lon() - lon0) * kx, (l.lat() - lat0) * ky}; };

  RoadGraph g;
  g.name = std::filesystem::path(path).stem().string();
  std::unordered_map<osmium::object_id_type, int> index;
  auto intersection = [&](osmium::object_id_type id) {
    auto [it, added] = index.try_emplace(id, static_cast<int>(g.nodes.size()));
    if (added) g.nodes.push_back(metres(c.places.at(id)));
    return it->second;
  };
  auto add_roads = [&](const WayRecord& w, int a, int b, double length) {
    Road r;
    r.type = w.kind->type, r.speed = w.speed, r.length = std::max(length, 0.5);
    if (w.forward) r.from = a, r.to = b, r.lanes = w.lanes_forward, g.roads.push_back(r);
    if (w.backward) r.from = b, r.to = a, r.lanes = w.lanes_backward, g.roads.push_back(r);
  };
  for (const WayRecord& w : c.ways) {
    // runs of consecutive nodes that are in the file, each cut at its intersections
    size_t k = 0;
    while (k < w.nodes.size()) {
      if (!c.places.contains(w.nodes[k])) { ++k; continue; }
      size_t start = k;
      double length = 0.0;
      for (++k; k < w.nodes.size() && c.places.contains(w.nodes[k]); ++k) {
        const Intersection p = metres(c.places.at(w.nodes[k - 1])), q = metres(c.places.at(w.nodes[k]));
        length += std::hypot(q.x - p.x, q.y - p.y);
        const bool last = k + 1 == w.nodes.size() || !c.places.contains(w.nodes[k + 1]);
        if (!(uses.at(w.nodes[k]) >= 2 || last)) continue;
        if (w.nodes[k] == w.nodes[start]) {
          // a closed loop with one intersection: cut it at its middle node as well
          if (k - start < 2) { start = k, length = 0.0; continue; }
          const size_t mid = (start + k) / 2;
          double first = 0.0;
          for (size_t j = start + 1; j <= mid; ++j) {
            const Intersection a = metres(c.places.at(w.nodes[j - 1])), b = metres(c.places.at(w.nodes[j]));
            first += std::hypot(b.x - a.x, b.y - a.y);
          }
          const int s = intersection(w.nodes[start]), m = intersection(w.nodes[mid]);
          add_roads(w, s, m, first);
          add_roads(w, m, s, length - first);
        } else {
          add_roads(w, intersection(w.nodes[start]), intersection(w.nodes[k]), length);
        }
        if (g.nodes.size() > kMaxNodes || g.roads.size() > kMaxRoads)
          return Error{path + ": more than " + std::to_string(kMaxNodes) + " intersections or " + std::to_string(kMaxRoads) +
                       " roads (the road graph's limits)"};
        start = k, length = 0.0;
      }
    }
  }
  if (g.roads.empty()) return Error{path + ": no roads: the highway ways have fewer than two nodes in the file"};
  if (Status s = g.Validate(); !s) return Error{path + ": " + s.error().message};
  return g;
}

}  // namespace

bool IsOsmPath(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".osm" || ext == ".OSM";
}

Result<RoadGraph> ImportOsm(const std::string& path) {
  Result<std::string> bytes = engine::ReadFileBounded(path);
  if (!bytes) return bytes.error();
  Collector c;
  try {
    osmium::io::File file(bytes->data(), bytes->size(), "osm");
    osmium::io::Reader reader(file, osmium::osm_entity_bits::node | osmium::osm_entity_bits::way, osmium::io::read_meta::no);
    osmium::apply(reader, c);
    reader.close();
  } catch (const osmium::xml_error& e) {
    return Error{path + ":" + std::to_string(e.line) + ":" + std::to_string(e.column) + ": not OpenStreetMap XML: " +
                 engine::SanitizeUtf8(e.error_string)};
  } catch (const std::exception& e) {
    // osmium's other refusals (no version on <osm>, a bad id or coordinate): its message, one line
    std::string what = engine::SanitizeUtf8(e.what());
    for (char& ch : what)
      if (ch == '\n' || ch == '\r') ch = ' ';
    return Error{path + ": not OpenStreetMap XML: " + what};
  }
  return BuildGraph(c, path);
}

}  // namespace apprentice::tasks::routes
