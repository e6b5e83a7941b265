// The parking lot's model: geometry, validation, files, the clearance field, collisions and path
// features (hand-derived values and brute-force references).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "engine/rng.h"
#include "tasks/parking_lot/features.h"
#include "tasks/parking_lot/lot.h"

namespace apprentice::tasks::parking {
namespace {

constexpr double kPi = std::numbers::pi;
const std::string kAssets = APPRENTICE_ASSETS_DIR "/parking_lot/";

// a 20 × 10 m lot with one parked car at (10, 2.5) across the x axis and one goal
Lot SmallLot() {
  Lot lot;
  lot.name = "small";
  lot.boundary = {{0, 0}, {20, 0}, {20, 10}, {0, 10}};
  Obstacle car;
  car.box = {{10, 2.5}, kPi / 2, 4.8, 2.0};
  lot.obstacles.push_back(car);
  lot.lanes.push_back({{1, 7}, {19, 7}, 4.0, false});
  lot.start = {3, 7, 0};
  lot.goals.push_back({"spot", {15, 7, 0}});
  return lot;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("parking_lot_test_" + name)).string();
}

// ---- geometry ----

TEST(ParkingGeometry, BoxCornersAndPolygonTests) {
  const OrientedBox b{{1, 2}, kPi / 2, 4, 2};
  const auto c = b.Corners();
  // rear-right of a car facing north at (1, 2): x + 1, y − 2
  EXPECT_NEAR(c[0].x(), 2.0, 1e-12);
  EXPECT_NEAR(c[0].y(), 0.0, 1e-12);
  EXPECT_NEAR(c[2].x(), 0.0, 1e-12);
  EXPECT_NEAR(c[2].y(), 4.0, 1e-12);
  const std::vector<Vec2> square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_TRUE(PointInPolygon({1, 1}, square));
  EXPECT_TRUE(PointInPolygon({2, 1}, square));  // on an edge
  EXPECT_FALSE(PointInPolygon({2.01, 1}, square));
  EXPECT_NEAR(DistanceToOutline({3, 3}, square), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(SignedArea2(square), 8.0, 1e-12);
  EXPECT_TRUE(IsSimplePolygon(square));
  EXPECT_FALSE(IsSimplePolygon({{0, 0}, {2, 2}, {2, 0}, {0, 2}}));  // a bow tie
  EXPECT_FALSE(IsSimplePolygon({{0, 0}, {1, 0}, {2, 0}}));          // no area
  // a concave "C": a box in the notch touches nothing, one across the back does
  const std::vector<Vec2> c_shape{{0, 0}, {6, 0}, {6, 1}, {1, 1}, {1, 5}, {6, 5}, {6, 6}, {0, 6}};
  EXPECT_TRUE(IsSimplePolygon(c_shape));
  const auto in_notch = OrientedBox{{4, 3}, 0, 3, 2}.Corners();
  EXPECT_FALSE(PolygonsOverlap({in_notch.begin(), in_notch.end()}, c_shape));
  const auto across = OrientedBox{{0.5, 3}, 0, 2, 1}.Corners();
  EXPECT_TRUE(PolygonsOverlap({across.begin(), across.end()}, c_shape));
  // containment without crossing edges
  const auto inner = OrientedBox{{1, 1}, 0.3, 0.5, 0.5}.Corners();
  EXPECT_TRUE(PolygonsOverlap({inner.begin(), inner.end()}, square));
  EXPECT_NEAR(WrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(-kPi / 2 - 2 * kPi), -kPi / 2, 1e-12);
}

TEST(ParkingGeometry, PrincipalDirectionsComeFromLanes) {
  Lot lot = SmallLot();
  lot.lanes.push_back({{5, 1}, {5, 9}, 3.0, true});
  lot.lanes.push_back({{19, 8}, {1, 8}, 3.0, false});  // antiparallel: the same direction mod π
  const auto d = lot.PrincipalDirections();
  ASSERT_EQ(d.size(), 2u);
  EXPECT_NEAR(d[0], 0.0, 1e-9);
  EXPECT_NEAR(d[1], kPi / 2, 1e-9);
  lot.lanes.clear();
  EXPECT_EQ(lot.PrincipalDirections().size(), 2u);  // the boundary's edge and its normal
}

// ---- validation ----

TEST(ParkingLot, ValidationMessages) {
  EXPECT_TRUE(SmallLot().Validate().ok()) << SmallLot().Validate().error().message;
  Lot empty;
  ASSERT_FALSE(empty.Validate().ok());
  EXPECT_NE(empty.Validate().error().message.find("the lot is empty"), std::string::npos);

  Lot goal_in = SmallLot();
  goal_in.goals[0].pose = {10, 3, kPi / 2};
  ASSERT_FALSE(goal_in.Validate().ok());
  EXPECT_NE(goal_in.Validate().error().message.find("goal 0 \"spot\" at (10.00, 3.00) is inside obstacle 0 (car)"),
            std::string::npos)
      << goal_in.Validate().error().message;

  Lot start_off = SmallLot();
  start_off.start = {1, 7, 0};  // the rear overhangs x = 0
  ASSERT_FALSE(start_off.Validate().ok());
  EXPECT_NE(start_off.Validate().error().message.find("the start at (1.00, 7.00) is off the lot"),
            std::string::npos);

  Lot no_goal = SmallLot();
  no_goal.goals.clear();
  EXPECT_NE(no_goal.Validate().error().message.find("no goal spot"), std::string::npos);

  Lot bow_tie = SmallLot();
  Obstacle p;
  p.shape = Obstacle::Shape::kPolygon;
  p.kind = "island";
  p.polygon = {{5, 5}, {6, 6}, {6, 5}, {5, 6}};
  bow_tie.obstacles.push_back(p);
  EXPECT_NE(bow_tie.Validate().error().message.find("obstacle 1 (island): not a simple polygon"), std::string::npos);

  Lot bad_lane = SmallLot();
  bad_lane.lanes[0].to = bad_lane.lanes[0].from;
  EXPECT_NE(bad_lane.Validate().error().message.find("lane 0"), std::string::npos);
}

// ---- files ----

TEST(ParkingLotFiles, RoundTripIsExact) {
  Lot lot = SmallLot();
  Obstacle p;
  p.shape = Obstacle::Shape::kPolygon;
  p.kind = "island";
  p.polygon = {{14, 0.5}, {18, 0.5}, {16, 3.0}};
  lot.obstacles.push_back(p);
  const std::string path = TempPath("roundtrip.json");
  ASSERT_TRUE(SaveLot(path, lot).ok());
  Result<Lot> back = LoadLot(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(LotToJson(*back).dump(), LotToJson(lot).dump());
  std::filesystem::remove(path);
}

TEST(ParkingLotFiles, BadFilesNameThePathAndAreNotOverwritten) {
  const std::string path = TempPath("bad.json");
  auto write = [&](const std::string& text) { std::ofstream(path) << text; };
  engine::Json doc = LotToJson(SmallLot());
  doc["lot"]["goals"][0]["pose"] = engine::Json::array({10, 3, kPi / 2});
  write(doc.dump());
  Result<Lot> r = LoadLot(path);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(path), std::string::npos);
  EXPECT_NE(r.error().message.find("/lot"), std::string::npos);
  EXPECT_NE(r.error().message.find("inside obstacle 0"), std::string::npos) << r.error().message;

  doc = LotToJson(SmallLot());
  doc["lot"]["obstacles"][0]["box"]["length"] = "long";
  write(doc.dump());
  r = LoadLot(path);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("/lot/obstacles/0/box/length"), std::string::npos) << r.error().message;

  doc = LotToJson(SmallLot());
  doc["version"] = 99;
  write(doc.dump());
  EXPECT_FALSE(LoadLot(path).ok());

  // an invalid lot is not saved over the existing file
  Lot invalid = SmallLot();
  invalid.goals.clear();
  write("keep me");
  EXPECT_FALSE(SaveLot(path, invalid).ok());
  std::ifstream in(path);
  std::string kept((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(kept, "keep me");
  std::filesystem::remove(path);
}

TEST(ParkingLotFiles, PresetsLoadAndDiffer) {
  std::vector<Lot> lots;
  for (const char* name : {"training", "test-behind", "test-aisle", "test-angled"}) {
    Result<Lot> lot = LoadLot(kAssets + name + ".json");
    ASSERT_TRUE(lot.ok()) << lot.error().message;
    EXPECT_EQ(lot->name, name);
    EXPECT_GE(lot->obstacles.size(), 10u);
    lots.push_back(*lot);
  }
  EXPECT_NE(LotToJson(lots[0]).dump(), LotToJson(lots[1]).dump());
  EXPECT_NEAR(lots[3].PrincipalDirections()[0], kPi / 6, 1e-5);
}

// ---- clearance and collisions ----

TEST(ParkingClearance, FieldMatchesExactDistanceWithinItsBound) {
  const Lot lot = SmallLot();
  const DistanceField field(lot, 0.2);
  // hand values
  EXPECT_NEAR(DistanceField::Exact(lot, {10, 7}), 2.1, 1e-12);  // to the car top at y = 4.9
  EXPECT_NEAR(DistanceField::Exact(lot, {3, 8.5}), 1.5, 1e-12);  // to the boundary at y = 10
  EXPECT_NEAR(DistanceField::Exact(lot, {10, 6}), 1.1, 1e-12);  // car top edge at y = 4.9
  EXPECT_EQ(DistanceField::Exact(lot, {10, 3}), 0.0);         // inside the car
  EXPECT_EQ(DistanceField::Exact(lot, {-1, 3}), 0.0);         // off the lot
  engine::Rng rng(7);
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const Vec2 p(20 * rng.Uniform(), 10 * rng.Uniform());
    worst = std::max(worst, std::abs(field.At(p) - DistanceField::Exact(lot, p)));
  }
  EXPECT_LE(worst, field.MaxError());
  EXPECT_GT(worst, 0.0);
}

TEST(ParkingCollision, FastPathAgreesWithExactChecks) {
  const Lot lot = SmallLot();
  const CollisionChecker checker(lot, 0.2);
  EXPECT_TRUE(checker.IsFree(lot.start));
  EXPECT_FALSE(checker.IsFree({10, 3, 0}));          // on the parked car
  EXPECT_TRUE(checker.IsFree({10, 6.0, 0}) == checker.IsFreeExact({10, 6.0, 0}));
  // exact contact: bottom edge at 4.95 clears the car top at 4.9; at 5.8 − 0.95 = 4.85 it overlaps
  EXPECT_TRUE(checker.IsFreeExact({10, 5.9, 0}));
  EXPECT_FALSE(checker.IsFreeExact({10, 5.8, 0}));
  EXPECT_FALSE(checker.IsFree({2.2, 7, 0}));        // rear at −0.05: off the lot
  EXPECT_TRUE(checker.IsFree({2.3, 7, 0}));
  engine::Rng rng(3);
  int free = 0;
  for (int i = 0; i < 3000; ++i) {
    const Pose p{20 * rng.Uniform(), 10 * rng.Uniform(), 2 * kPi * rng.Uniform()};
    const bool exact = checker.IsFreeExact(p);
    ASSERT_EQ(checker.IsFree(p), exact) << p.x << " " << p.y << " " << p.theta;
    free += exact;
  }
  EXPECT_GT(free, 300);
  EXPECT_LT(free, 2700);
}

// ---- features ----

// a lot with no obstacles near the test paths: 200 × 200 m, lanes along x (one-way east)
Lot OpenLot() {
  Lot lot;
  lot.boundary = {{0, 0}, {200, 0}, {200, 200}, {0, 200}};
  lot.lanes.push_back({{0, 100}, {200, 100}, 20.0, false});
  lot.start = {100, 100, 0};
  lot.goals.push_back({"g", {110, 100, 0}});
  return lot;
}

Path Straight(Vec2 from, double heading, double length, bool reverse, int n) {
  Path p;
  const Vec2 f(std::cos(heading), std::sin(heading));
  for (int i = 0; i <= n; ++i) {
    const double s = length * i / n * (reverse ? -1 : 1);
    p.push_back({{from.x() + s * f.x(), from.y() + s * f.y(), heading}, reverse && i > 0});
  }
  return p;
}

TEST(ParkingFeatures, StraightSegment) {
  const Lot lot = OpenLot();
  const DistanceField field(lot, 1.0);
  const FeatureMap map(lot, field);
  const Eigen::VectorXd raw = map.Raw(Straight({100, 100}, 0.0, 10.0, false, 40));
  EXPECT_NEAR(raw[kLength], 10.0, 1e-9);
  EXPECT_EQ(raw[kReverseLength], 0.0);
  EXPECT_EQ(raw[kCusps], 0.0);
  EXPECT_NEAR(raw[kCurvature], 0.0, 1e-12);
  EXPECT_NEAR(raw[kCurvatureChange], 0.0, 1e-12);
  EXPECT_NEAR(raw[kProximity], 0.0, 1e-12);     // 100 m from the boundary
  EXPECT_NEAR(raw[kMisalignment], 0.0, 1e-12);  // along the lane
  EXPECT_NEAR(raw[kAgainstLane], 0.0, 1e-12);   // with the traffic
  // the same line driven west: fully against the one-way lane; at 45°: misaligned by sin² = ½
  EXPECT_NEAR(map.Raw(Straight({110, 100}, kPi, 10.0, false, 10))[kAgainstLane], 10.0, 1e-9);
  const Eigen::VectorXd diag = map.Raw(Straight({100, 95}, kPi / 4, 10.0, false, 10));
  EXPECT_NEAR(diag[kMisalignment], 5.0, 1e-9);
  // reversing west while facing east travels west... no: facing east and reversing moves west
  const Eigen::VectorXd rev = map.Raw(Straight({110, 100}, 0.0, 10.0, true, 10));
  EXPECT_NEAR(rev[kReverseLength], 10.0, 1e-9);
  EXPECT_NEAR(rev[kAgainstLane], 10.0, 1e-9);
  EXPECT_EQ(rev[kCusps], 0.0);
  // normalised: divided by L_ref = 400
  EXPECT_NEAR(map.Compute(Straight({100, 100}, 0.0, 10.0, false, 40))[kLength], 10.0 / 400.0, 1e-12);
}

TEST(ParkingFeatures, CircleArc) {
  const Lot lot = OpenLot();
  const DistanceField field(lot, 1.0);
  const FeatureMap map(lot, field);
  // a quarter circle of radius R = 5 about (100, 100), counter-clockwise, 9 coarse steps
  const double R = 5.0;
  Path p;
  for (int i = 0; i <= 9; ++i) {
    const double a = -kPi / 2 + (kPi / 2) * i / 9;
    p.push_back({{100 + R * std::cos(a), 100 + R * std::sin(a), a + kPi / 2}, false});
  }
  const Eigen::VectorXd raw = map.Raw(p);
  EXPECT_NEAR(raw[kLength], R * kPi / 2, 1e-9);                   // exact arc length from chords
  EXPECT_NEAR(raw[kCurvature], (kPi / 2 * R) / (R * R), 1e-9);    // ∫ κ² ds = s / R²
  EXPECT_NEAR(raw[kCurvatureChange], 0.0, 1e-9);                  // constant κ
  // ∫ sin²(θ) dθ·R over θ ∈ [0, π/2] (heading from 0 to π/2, one direction 0): R·π/4, midpoint rule
  double expect = 0.0;
  for (int i = 0; i < 9; ++i) {
    const double th = (kPi / 2) * (i + 0.5) / 9;
    expect += std::sin(th) * std::sin(th) * R * (kPi / 2) / 9;
  }
  EXPECT_NEAR(raw[kMisalignment], expect, 1e-9);
  EXPECT_NEAR(raw[kMisalignment], R * kPi / 4, 0.01);
}

TEST(ParkingFeatures, OneCuspAndCurvatureJumps) {
  const Lot lot = OpenLot();
  const DistanceField field(lot, 1.0);
  const FeatureMap map(lot, field);
  // 6 m forward east, then 4 m back: one cusp, 4 m reverse
  Path p = Straight({100, 100}, 0.0, 6.0, false, 6);
  const Path back = Straight({106, 100}, 0.0, 4.0, true, 4);
  p.insert(p.end(), back.begin() + 1, back.end());
  Eigen::VectorXd raw = map.Raw(p);
  EXPECT_NEAR(raw[kLength], 10.0, 1e-9);
  EXPECT_NEAR(raw[kReverseLength], 4.0, 1e-9);
  EXPECT_EQ(raw[kCusps], 1.0);
  EXPECT_NEAR(map.Compute(p)[kCusps], 0.1, 1e-12);
  // standing samples (a car waiting) change nothing
  Path waiting = p;
  waiting.insert(waiting.begin() + 3, waiting[2]);
  EXPECT_NEAR((map.Raw(waiting) - raw).norm(), 0.0, 1e-12);
  // straight then a left arc of radius 4: curvature jumps once by 1/4
  Path q = Straight({100, 100}, 0.0, 4.0, false, 4);
  for (int i = 1; i <= 8; ++i) {
    const double a = -kPi / 2 + (kPi / 2) * i / 8;
    q.push_back({{104 + 4 * std::cos(a), 104 + 4 * std::sin(a), a + kPi / 2}, false});
  }
  raw = map.Raw(q);
  EXPECT_NEAR(raw[kCurvatureChange], 0.25, 1e-9);
  EXPECT_NEAR(raw[kCurvature], (2 * kPi) / 16.0, 1e-9);  // s / R² = 2π / 16
  EXPECT_NEAR(map.Compute(q)[kCurvatureChange], 0.25 * 4.0 / 10.0, 1e-9);
}

TEST(ParkingFeatures, ProximityFromTheDistanceField) {
  Lot lot = OpenLot();
  Obstacle wall;
  wall.box = {{100, 97}, 0.0, 40.0, 2.0};  // top edge at y = 98
  lot.obstacles.push_back(wall);
  const DistanceField field(lot, 0.25);
  const FeatureMap map(lot, field);
  // a car centre at y = 100: distance 2 from the wall, clearance 2 − 0.95 = 1.05, potential
  // (1 − 1.05/2)² = 0.225625, over 10 m
  const Eigen::VectorXd raw = map.Raw(Straight({95, 100}, 0.0, 10.0, false, 20));
  EXPECT_NEAR(map.Clearance({100, 100, 0}), 1.05, field.MaxError());
  EXPECT_NEAR(raw[kProximity], 10 * 0.225625, 10 * 2 * field.MaxError() / 2.0 + 1e-9);
  // 5 m away: no potential
  EXPECT_NEAR(map.Raw(Straight({95, 104}, 0.0, 10.0, false, 20))[kProximity], 0.0, 1e-12);
}

}  // namespace
}  // namespace apprentice::tasks::parking
