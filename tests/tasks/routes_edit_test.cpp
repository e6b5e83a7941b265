// Drawing a road graph by hand in the routes task (session_edit.cpp) through its pointer and keys,
// as the scene view calls them: intersections placed by clicks, roads by drags, a road's type,
// speed, lanes and direction set by keys, undo, and a trip demonstrated on the drawn map.

#include <gtest/gtest.h>

#include <filesystem>

#include "engine/input.h"
#include "tasks/routes/session.h"

namespace apprentice::tasks::routes {
namespace {

using engine::KeyInput;
using engine::Vec2;

Vec2 At(double x, double y) { return {static_cast<float>(x / 10.0), static_cast<float>(y / 10.0)}; }  // metres → scene

void Click(RoutesTask& t, double x, double y) {
  t.PointerDown(At(x, y), {});
  t.PointerUp(At(x, y), {});
}

void Drag(RoutesTask& t, double x0, double y0, double x1, double y1) {
  t.PointerDown(At(x0, y0), {});
  t.PointerDrag(At((x0 + x1) / 2, (y0 + y1) / 2), {});
  t.PointerDrag(At(x1, y1), {});
  t.PointerUp(At(x1, y1), {});
}

void Press(RoutesTask& t, int key) {
  KeyInput k;
  k.pressed = {key};
  t.Keys(k, 0.016);
}

TEST(RoutesDrawing, ClicksPlaceIntersectionsDragsBuildRoadsKeysSetThem) {
  RoutesTask t;
  ASSERT_TRUE(t.OpenPreset("blank"));
  ASSERT_TRUE(t.drawing());
  EXPECT_EQ(t.graph().nodes.size(), 0u);
  Click(t, 0, 0);
  Click(t, 300, 0);
  Click(t, 300, 300);
  ASSERT_EQ(t.graph().nodes.size(), 3u);
  EXPECT_DOUBLE_EQ(t.graph().nodes[1].x, 300.0);

  Drag(t, 5, 3, 296, -4);  // from near intersection 0 to near 1: a two-way street
  ASSERT_EQ(t.graph().roads.size(), 2u);
  EXPECT_EQ(t.graph().roads[0].from, 0);
  EXPECT_EQ(t.graph().roads[0].to, 1);
  EXPECT_EQ(t.graph().roads[1].from, 1);
  EXPECT_EQ(t.graph().roads[1].to, 0);
  EXPECT_DOUBLE_EQ(t.graph().roads[0].length, 300.0);
  EXPECT_EQ(t.graph().roads[0].type, RoadType::kStreet);
  Drag(t, 300, 0, 300, 300);
  Drag(t, 300, 300, 600, 300);  // into empty ground: its far intersection is placed too
  ASSERT_EQ(t.graph().nodes.size(), 4u);
  ASSERT_EQ(t.graph().roads.size(), 6u);
  EXPECT_TRUE(t.graph().Validate());

  // a click on the middle of road 0 → 1 selects it; T makes it an arterial (both directions, at
  // its default 60 km/h), ↑ 70 km/h, → a second lane, O one-way
  Click(t, 150, 2);
  ASSERT_GE(t.selected_road(), 0);
  const int r = t.selected_road();
  Press(t, 'T');
  EXPECT_EQ(t.graph().roads[0].type, RoadType::kArterial);
  EXPECT_EQ(t.graph().roads[1].type, RoadType::kArterial);
  EXPECT_NEAR(t.graph().roads[0].speed * 3.6, 60.0, 1e-9);
  Press(t, engine::keys::kUp);
  EXPECT_NEAR(t.graph().roads[1].speed * 3.6, 70.0, 1e-9);
  Press(t, engine::keys::kRight);
  EXPECT_EQ(t.graph().roads[0].lanes, 2);
  EXPECT_EQ(t.graph().roads[1].lanes, 2);
  Press(t, 'O');
  EXPECT_EQ(t.graph().roads.size(), 5u);
  int between = 0;
  for (const Road& road : t.graph().roads) between += (road.from == 0 && road.to == 1) || (road.from == 1 && road.to == 0);
  EXPECT_EQ(between, 1);
  (void)r;

  // undo: two-way again, then one lane, 60 km/h, a street, …, back to the blank map
  ASSERT_TRUE(t.Undo());
  EXPECT_EQ(t.graph().roads.size(), 6u);
  ASSERT_TRUE(t.Undo());
  EXPECT_EQ(t.graph().roads[0].lanes, 1);
  ASSERT_TRUE(t.Undo());
  ASSERT_TRUE(t.Undo());
  EXPECT_EQ(t.graph().roads[0].type, RoadType::kStreet);
  while (t.Undo()) {
  }
  EXPECT_EQ(t.graph().nodes.size(), 0u);
  EXPECT_EQ(t.graph().roads.size(), 0u);
}

TEST(RoutesDrawing, ATripOnTheDrawnMapGoesWithADeletedRoadAndTheMapSaves) {
  RoutesTask t;
  ASSERT_TRUE(t.OpenPreset("blank"));
  for (double x : {0.0, 200.0, 400.0}) Click(t, x, 0);
  Drag(t, 0, 0, 200, 0);
  Drag(t, 200, 0, 400, 0);
  Press(t, 'E');  // demonstrate
  ASSERT_FALSE(t.drawing());
  Click(t, 0, 0);
  Click(t, 400, 0);
  ASSERT_EQ(t.demonstrating().size(), 2u);
  Press(t, engine::keys::kEnter);
  ASSERT_EQ(t.trips().size(), 1u);

  const std::string path = (std::filesystem::temp_directory_path() / "apprentice-drawn.json").string();
  ASSERT_TRUE(t.Save(path));
  RoutesTask u;
  ASSERT_TRUE(u.Open(path));
  EXPECT_EQ(u.graph().roads.size(), 4u);
  std::filesystem::remove(path);

  Press(t, 'E');
  Click(t, 300, 1);  // the road 200 → 400 (or its twin)
  ASSERT_GE(t.selected_road(), 0);
  Press(t, engine::keys::kDelete);
  EXPECT_EQ(t.graph().roads.size(), 2u);
  EXPECT_TRUE(t.trips().empty());
  ASSERT_TRUE(t.Undo());
  EXPECT_EQ(t.trips().size(), 1u);
  EXPECT_TRUE(ValidateTrip(t.graph(), t.trips()[0]));
}

}  // namespace
}  // namespace apprentice::tasks::routes
