#pragma once
// The road network of the route-prediction task (docs/routes.md; after Ziebart, Maas, Dey &
// Bagnell 2008, "Navigate Like a Cabbie"): intersections and directed roads, each road with its
// type, length, free-flow speed, lanes and per-road attributes (accidents, construction,
// congestion, rush-hour share; seeded where no data exists), a seeded city generator, the
// edge-to-edge graph with its turn types, and trips (demonstrated routes) as road sequences.
// Files: versioned JSON (graph_io.cpp, docs/routes.md "Files"). No GL, no ImGui.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "engine/result.h"

namespace apprentice::tasks::routes {

enum class RoadType { kHighway = 0, kArterial = 1, kStreet = 2, kRamp = 3 };
inline constexpr int kNumRoadTypes = 4;
/// "highway", "arterial", "street", "ramp".
const char* RoadTypeName(RoadType t);
bool RoadTypeFromName(const std::string& name, RoadType* out);

struct Intersection {
  double x = 0.0, y = 0.0;  ///< metres, x east, y north
};

/// One directed road (a two-way street is two roads). Attributes are in [0, 1] except the counts.
struct Road {
  int from = 0, to = 0;  ///< intersection indices
  RoadType type = RoadType::kStreet;
  double length = 0.0;        ///< metres (the straight distance unless given)
  double speed = 13.9;        ///< free-flow speed, m/s
  int lanes = 1;              ///< 1 … 8
  int accidents = 0;          ///< reported accidents on the road (seeded)
  bool construction = false;  ///< under construction (seeded)
  double congestion = 0.0;    ///< share of free-flow speed lost to congestion, 0 … 0.9 (seeded)
  double rush_hour = 0.0;     ///< share of trips on it made at rush hour, 0 … 1 (seeded)
  /// The road's course between its intersections, in driving order (an OSM way's nodes between
  /// them), metres; empty: a straight road. Drawn as such; the turns at its ends follow it.
  std::vector<Intersection> shape;
};

/// Turn types of a transition road → road, by the heading change (|Δ| ≤ 30°: straight, > 150°:
/// U-turn; left is counter-clockwise).
enum class Turn { kStraight = 0, kLeft = 1, kRight = 2, kUTurn = 3 };
inline constexpr int kNumTurns = 4;

struct RoadGraph {
  std::string name = "city";
  std::vector<Intersection> nodes;
  std::vector<Road> roads;
  /// Turns not allowed (OSM turn restrictions): road a → road b, with roads[a].to == roads[b].from.
  /// BuildEdgeGraph leaves them out.
  std::vector<std::pair<int, int>> banned_turns;

  /// Every road between existing, distinct intersections with finite, positive length and speed.
  Status Validate() const;
};

/// The edge-to-edge graph (CSR): transition t = (road a → road b) with b.from == a.to, unless banned.
struct EdgeGraph {
  std::vector<int> offsets;  ///< roads+1: transitions of road a are [offsets[a], offsets[a+1])
  std::vector<int> target;   ///< the road b of each transition
  std::vector<Turn> turn;
  int NumRoads() const { return static_cast<int>(offsets.size()) - 1; }
  int NumTransitions() const { return static_cast<int>(target.size()); }
};
EdgeGraph BuildEdgeGraph(const RoadGraph& g);
Turn TurnBetween(const RoadGraph& g, int a, int b);

/// A route: consecutive roads (roads[k].to == roads[k+1].from); the trip starts on roads.front()
/// and ends on entering roads.back() (the destination).
struct Trip {
  std::string driver = "person";  ///< "simulated-N", "person"
  std::vector<int> roads;
};
/// Checks the trip against the graph (connected, at least two roads).
Status ValidateTrip(const RoadGraph& g, const Trip& t);
/// Total length of a trip's roads after the first (what it drives), metres.
double DrivenLength(const RoadGraph& g, const std::vector<int>& roads);

/// The seeded city (docs/routes.md, "The city"): a grid of streets every `block` metres, every
/// `arterial_every`-th line an arterial with two lanes, a share of one-way streets, a ring road
/// (highway) around the grid joined by ramps, accidents, construction and congestion seeded.
struct CityOptions {
  int columns = 8, rows = 8;
  double block = 200.0;
  int arterial_every = 3;
  double one_way_share = 0.25;
  bool ring = true;
  uint64_t seed = 1;
};
RoadGraph GenerateCity(const CityOptions& options);

// ---- files (graph_io.cpp) ----
inline constexpr const char* kGraphFormat = "apprentice.routes.graph";
inline constexpr int kGraphVersion = 1;
inline constexpr const char* kTripsFormat = "apprentice.routes.trips";
inline constexpr int kTripsVersion = 1;
/// Limits (docs/file-formats.md, Limits; docs/routes.md).
inline constexpr size_t kMaxNodes = 200000, kMaxRoads = 500000, kMaxTrips = 100000, kMaxTripRoads = 10000;
inline constexpr size_t kMaxShapePoints = 10000, kMaxBannedTurns = 500000;

Result<RoadGraph> LoadGraph(const std::string& path);
Status SaveGraph(const std::string& path, const RoadGraph& g);
/// Trips on `g` (each checked against it).
Result<std::vector<Trip>> LoadTrips(const std::string& path, const RoadGraph& g);
Status SaveTrips(const std::string& path, const std::vector<Trip>& trips, const std::string& graph_name);

// ---- OpenStreetMap (osm_import.cpp, libosmium) ----
/// The drivable highway=* ways of an OSM XML file as a road graph (docs/routes.md,
/// "OpenStreetMap"): types, speeds (maxspeed or the type's default), lanes and one-way streets
/// from the tags, intersections where ways meet, each road's course (its way's nodes between
/// them), turn restrictions (relations type=restriction, via a node) as banned turns. Refused with the file (and line:column for
/// malformed XML) when unreadable, not OSM XML, without drivable roads or past the limits.
Result<RoadGraph> ImportOsm(const std::string& path);
/// Whether `path` names an OSM XML file (".osm"): Open and the commands import it.
bool IsOsmPath(const std::string& path);

}  // namespace apprentice::tasks::routes
