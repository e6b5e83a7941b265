// OpenStreetMap import (osm_import.cpp, libosmium): the hand-written extract assets/routes/
// small-town.osm, whose expected graph is worked out from its tags in the file's comments and
// below, and the refusals (a missing file, malformed XML with its line, no drivable roads).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "tasks/routes/graph.h"
#include "tasks/routes/path_model.h"
#include "tasks/routes/session.h"
#include "tasks/task.h"

namespace apprentice::tasks::routes {
namespace {

std::string Asset() { return AssetPath("routes/small-town.osm"); }

// the roads between two intersections, found by their places (metres from the mean latitude)
std::vector<const Road*> RoadsNear(const RoadGraph& g, const Intersection& a, const Intersection& b) {
  auto near = [&](int n, const Intersection& p) { return std::hypot(g.nodes[static_cast<size_t>(n)].x - p.x, g.nodes[static_cast<size_t>(n)].y - p.y) < 1.0; };
  std::vector<const Road*> out;
  for (const Road& r : g.roads)
    if (near(r.from, a) && near(r.to, b)) out.push_back(&r);
  return out;
}

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(RoutesOsm, SmallTownHasTheRoadsItsTagsDescribe) {
  Result<RoadGraph> g = ImportOsm(Asset());
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_EQ(g->name, "small-town");
  // intersections: way ends and shared nodes (1 2 3 4 10 11 12 13 14 15 20 21 22 36 40) and the
  // roundabout's middle node 42, where its closed loop is cut; node 5 and the bend 16 are not
  EXPECT_EQ(g->nodes.size(), 16u);
  // Main 4 segments × 2, Elm 2 × 2, Oak 2 (one-way), Pine 2 (one-way), North 2 × 2, motorway 2
  // (cut where node 99 leaves the file), link 1, roundabout 2, service 2; no footway,
  // construction or building
  EXPECT_EQ(g->roads.size(), 27u);
  std::map<RoadType, int> types;
  for (const Road& r : g->roads) ++types[r.type];
  EXPECT_EQ(types[RoadType::kHighway], 2);
  EXPECT_EQ(types[RoadType::kRamp], 1);
  EXPECT_EQ(types[RoadType::kArterial], 8 + 4 + 2);  // primary, secondary, tertiary
  EXPECT_EQ(types[RoadType::kStreet], 4 + 2 + 2 + 2);

  // 0.001° of latitude is 111.195 m (mean earth radius)
  const double ky = 6371008.8 * 3.14159265358979 / 180.0;
  // Main Street from node 2 to node 3: 0.002° of longitude east, same latitude; two-way, 4 lanes
  // in all (2 each way), 50 km/h
  const Road* main = nullptr;
  for (const Road& r : g->roads) {
    const Intersection &a = g->nodes[static_cast<size_t>(r.from)], &b = g->nodes[static_cast<size_t>(r.to)];
    if (r.type == RoadType::kArterial && r.lanes == 2 && std::abs(a.y - b.y) < 1e-6 && b.x > a.x && r.length > 140 &&
        r.length < 160)
      main = &r;
  }
  ASSERT_NE(main, nullptr);
  EXPECT_NEAR(main->speed, 50 / 3.6, 1e-9);
  // Oak Street: one-way north from (8.004, 46.998) through Main, 20 mph, 1 lane
  int oak = 0;
  for (const Road& r : g->roads)
    if (std::abs(r.speed - 20 * 1.609344 / 3.6) < 1e-9) {
      ++oak;
      EXPECT_GT(g->nodes[static_cast<size_t>(r.to)].y, g->nodes[static_cast<size_t>(r.from)].y) << "Oak runs north only";
      EXPECT_NEAR(r.length, 0.002 * ky, 0.01);  // 0.002° of latitude
      EXPECT_EQ(r.lanes, 1);
    }
  EXPECT_EQ(oak, 2);
  // the motorway: maxspeed=none gives its default 100 km/h, one-way (implied) with 3 lanes,
  // heading east
  for (const Road& r : g->roads)
    if (r.type == RoadType::kHighway) {
      EXPECT_NEAR(r.speed, 100 / 3.6, 1e-9);
      EXPECT_EQ(r.lanes, 3);
      EXPECT_GT(g->nodes[static_cast<size_t>(r.to)].x, g->nodes[static_cast<size_t>(r.from)].x);
    }
  // Pine Street is one-way against its node order (oneway=-1): of the 30 km/h streets' roads
  // Elm gives two north and two south, Pine two south
  int north = 0, south = 0;
  for (const Road& r : g->roads)
    if (r.type == RoadType::kStreet && std::abs(r.speed - 30 / 3.6) < 1e-9)
      (g->nodes[static_cast<size_t>(r.to)].y > g->nodes[static_cast<size_t>(r.from)].y ? north : south) += 1;
  EXPECT_EQ(north, 2);
  EXPECT_EQ(south, 4);
  // North Street's first segment bends through node 16: longer than the straight line
  for (const Road& r : g->roads)
    if (r.type == RoadType::kArterial && r.lanes == 1 && r.speed == 50 / 3.6) {
      const Intersection &a = g->nodes[static_cast<size_t>(r.from)], &b = g->nodes[static_cast<size_t>(r.to)];
      EXPECT_GE(r.length + 1e-9, std::hypot(b.x - a.x, b.y - a.y));
    }
  EXPECT_TRUE(g->Validate());
}

TEST(RoutesOsm, ImportedTownRoutesFromTheMotorwayDownTheRamp) {
  Result<RoadGraph> g = ImportOsm(Asset());
  ASSERT_TRUE(g) << g.error().message;
  const PathModel m(*g);
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(kNumFeatures);
  theta[kFreeFlowMinutes] = -1.0;
  // from the motorway's first road to Main Street's westmost road east (node 1 → 2): the
  // fastest way goes down the link and through the town
  int motorway = -1, main_west = -1;
  for (size_t r = 0; r < g->roads.size(); ++r) {
    const Road& road = g->roads[r];
    if (road.type == RoadType::kHighway && motorway < 0) motorway = static_cast<int>(r);
    const Intersection &a = g->nodes[static_cast<size_t>(road.from)], &b = g->nodes[static_cast<size_t>(road.to)];
    if (road.type == RoadType::kArterial && road.lanes == 2 && b.x > a.x && std::abs(a.y - b.y) < 1e-6 &&
        (main_west < 0 || a.x < g->nodes[static_cast<size_t>(g->roads[static_cast<size_t>(main_west)].from)].x))
      main_west = static_cast<int>(r);
  }
  ASSERT_GE(motorway, 0);
  ASSERT_GE(main_west, 0);
  const std::vector<int> route = BestRoute(m, m.Rewards(theta), motorway, main_west, 40);
  ASSERT_FALSE(route.empty());
  bool ramp = false;
  for (int r : route) ramp |= g->roads[static_cast<size_t>(r)].type == RoadType::kRamp;
  EXPECT_TRUE(ramp);
}

TEST(RoutesOsm, RefusalsNameTheFileAndPlace) {
  Result<RoadGraph> missing = ImportOsm("/nonexistent/town.osm");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("/nonexistent/town.osm"), std::string::npos) << missing.error().message;

  const std::string bad = Write("apprentice-bad.osm", "<?xml version=\"1.0\"?>\n<osm version=\"0.6\">\n  <node id=\"1\" lat=\"1\" lon=\"2\">\n</osm>\n");
  Result<RoadGraph> malformed = ImportOsm(bad);
  ASSERT_FALSE(malformed);
  EXPECT_NE(malformed.error().message.find(bad + ":4:"), std::string::npos) << malformed.error().message;
  EXPECT_EQ(malformed.error().message.find('\n'), std::string::npos);

  const std::string paths = Write("apprentice-paths.osm",
                                  "<osm version=\"0.6\"><node id=\"1\" lat=\"1\" lon=\"2\"/><node id=\"2\" lat=\"1.001\" lon=\"2\"/>"
                                  "<way id=\"3\"><nd ref=\"1\"/><nd ref=\"2\"/><tag k=\"highway\" v=\"footway\"/></way></osm>");
  Result<RoadGraph> none = ImportOsm(paths);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find(paths + ": no roads"), std::string::npos) << none.error().message;

  const std::string unversioned = Write("apprentice-unversioned.osm", "<osm><node id=\"1\" lat=\"1\" lon=\"2\"/></osm>");
  Result<RoadGraph> version = ImportOsm(unversioned);
  ASSERT_FALSE(version);
  EXPECT_NE(version.error().message.find(unversioned + ": not OpenStreetMap XML"), std::string::npos) << version.error().message;
  for (const std::string& p : {bad, paths, unversioned}) std::filesystem::remove(p);
}

TEST(RoutesOsm, TheTaskOpensAnExtractAsANewUnsavedGraph) {
  RoutesTask task;
  ASSERT_TRUE(task.Open(Asset()));
  EXPECT_EQ(task.graph().roads.size(), 27u);
  EXPECT_TRUE(task.trips().empty());
  EXPECT_EQ(task.Path(), "");  // saving asks for a JSON path, never overwrites the .osm
}

}  // namespace
}  // namespace apprentice::tasks::routes
