// The parking lot's drawing into engine::DrawList: the primitives a lot, a car and a path give.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tasks/parking_lot/lot_draw.h"

namespace apprentice::tasks::parking {
namespace {

const std::string kAssets = APPRENTICE_ASSETS_DIR "/parking_lot/";

TEST(ParkingDraw, LotHasGroundObstaclesLanesGoalsAndStart) {
  const Lot lot = *LoadLot(kAssets + "training.json");
  engine::DrawList d;
  DrawLot(lot, &d);
  const size_t n = lot.obstacles.size();  // all boxes: one convex polygon each
  EXPECT_EQ(d.polygons.size(), 1 + n);  // the ground (a rectangle) and the obstacles
  EXPECT_EQ(d.polylines.size(), 1 + n + lot.goals.size() + 1);  // outlines: boundary, obstacles, goals, start
  for (const auto& l : d.polylines) EXPECT_TRUE(l.closed);
  EXPECT_EQ(d.segments.size(), 3 * lot.lanes.size());  // four one-way lanes: a line and a two-stroke arrow head
  ASSERT_EQ(d.texts.size(), lot.goals.size());
  EXPECT_EQ(d.texts[0].text, "north-6");
  // every polygon is counter-clockwise (DrawList's convention), convex and anti-aliased
  for (const auto& p : d.polygons) {
    ASSERT_EQ(p.points.size(), 4u);
    EXPECT_TRUE(p.antialiased);
    for (size_t i = 0; i < 4; ++i) {
      const auto &a = p.points[i], &b = p.points[(i + 1) % 4], &c = p.points[(i + 2) % 4];
      EXPECT_GT((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x), 0.0f);
    }
  }
}

TEST(ParkingDraw, AConcaveIslandIsFilledByTrianglesWithoutSeams) {
  Lot lot = *LoadLot(kAssets + "training.json");
  Obstacle l_shape;  // an L: concave at (1, 1)
  l_shape.kind = "island";
  l_shape.shape = Obstacle::Shape::kPolygon;
  l_shape.polygon = {{10, 10}, {14, 10}, {14, 11}, {11, 11}, {11, 14}, {10, 14}};
  lot.obstacles = {l_shape};
  engine::DrawList d;
  DrawLot(lot, &d);
  ASSERT_EQ(d.polygons.size(), 1u + 4u);  // the ground, then the L's n − 2 triangles
  EXPECT_TRUE(d.polygons[0].antialiased);
  double area = 0.0;
  for (size_t k = 1; k < d.polygons.size(); ++k) {
    const auto& p = d.polygons[k];
    ASSERT_EQ(p.points.size(), 3u);
    EXPECT_FALSE(p.antialiased) << "a triangle's anti-aliased fringe would show as a seam";
    const auto &a = p.points[0], &b = p.points[1], &c = p.points[2];
    const double twice = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    EXPECT_GT(twice, 0.0);
    area += twice / 2;
  }
  EXPECT_NEAR(area, 4 + 3, 1e-4);  // the L's area: 4 × 1 + 1 × 3
}

TEST(ParkingDraw, CarBodyWheelsAndHeading) {
  const CarShape car;  // 4.5 × 1.9
  engine::DrawList d;
  DrawCar(car, {10, 5, std::numbers::pi / 2}, 0xff0000ff, &d, 1.0);
  ASSERT_EQ(d.polygons.size(), 8u);  // body + 4 wheels + windscreen + 2 headlights
  // the front is marked: the windscreen and both headlights lie in the front (northern) half
  const LotDrawStyle style;
  for (size_t k = 5; k < 8; ++k)
    for (const auto& q : d.polygons[k].points) EXPECT_GT(q.y, 5.0f) << "polygon " << k;
  EXPECT_EQ(d.polygons[5].fill, style.windscreen);
  EXPECT_EQ(d.polygons[6].fill, style.headlight);
  EXPECT_EQ(d.polygons[7].fill, style.headlight);
  EXPECT_NEAR(d.polygons[6].points[2].y, 7.25f, 1e-5f);  // a headlight's front edge is the bumper
  const auto& body = d.polygons[0];
  ASSERT_EQ(body.points.size(), 4u);
  EXPECT_EQ(body.fill, 0xff0000ffu);
  // heading north: the body spans x 9.05..10.95, y 2.75..7.25; rear-right corner first
  EXPECT_NEAR(body.points[0].x, 10.95f, 1e-5f);
  EXPECT_NEAR(body.points[0].y, 2.75f, 1e-5f);
  EXPECT_NEAR(body.points[2].x, 9.05f, 1e-5f);
  EXPECT_NEAR(body.points[2].y, 7.25f, 1e-5f);
  ASSERT_EQ(d.segments.size(), 1u);  // heading: centre to the front bumper
  EXPECT_NEAR(d.segments[0].b.x, 10.0f, 1e-5f);
  EXPECT_NEAR(d.segments[0].b.y, 7.25f, 1e-5f);
  // the front wheels are turned by 30° at full lock, the rear ones are not
  auto angle = [](const engine::Polygon& w) { return std::atan2(w.points[1].y - w.points[0].y, w.points[1].x - w.points[0].x); };
  EXPECT_NEAR(angle(d.polygons[1]), std::numbers::pi / 2, 1e-5);
  EXPECT_NEAR(angle(d.polygons[3]), std::numbers::pi / 2 + std::numbers::pi / 6, 1e-5);
}

TEST(ParkingDraw, PathRunsByDirectionAndCusps) {
  Path p{{{0, 0, 0}, false}, {{1, 0, 0}, false}, {{2, 0, 0}, false}, {{1.5, 0, 0}, true}, {{1, 0, 0}, true}};
  const LotDrawStyle style;
  engine::DrawList d;
  DrawPath(p, &d, style);
  ASSERT_EQ(d.polylines.size(), 2u);
  EXPECT_EQ(d.polylines[0].color, style.forward);
  EXPECT_EQ(d.polylines[0].points.size(), 3u);
  EXPECT_EQ(d.polylines[1].color, style.reverse);
  EXPECT_EQ(d.polylines[1].points.size(), 3u);  // from the cusp
  ASSERT_EQ(d.discs.size(), 1u);
  EXPECT_EQ(d.discs[0].center.x, 2.0f);
  EXPECT_EQ(d.discs[0].center.y, 0.0f);
  engine::DrawList none;
  DrawPath({}, &none);
  EXPECT_TRUE(none.Empty());
}

}  // namespace
}  // namespace apprentice::tasks::parking
