// The parking-lot planner: OMPL BIT* over Reeds–Shepp curves under weighted path features, in its
// deterministic (seeded, iteration-bounded) mode.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>

#include "engine/hash.h"
#include "tests/tasks/parking_lot_test_util.h"
#include "tasks/parking_lot/planner.h"

namespace apprentice::tasks::parking {
namespace {

using test_util::kAssets;
using test_util::Load;
using test_util::Weights;

uint64_t HashPath(const Path& p) {
  engine::Fnv1a hash;
  for (const PathSample& s : p)
    for (double v : {s.pose.x, s.pose.y, s.pose.theta, s.reverse ? 1.0 : 0.0}) hash.AddDouble(v);
  return hash.Value();
}

TEST(ParkingPlanner, ReedsSheppCurveOfAStraightLine) {
  const LotPlanner planner(Load("training"));
  const Path p = planner.ReedsSheppCurve({5, 9, 0}, {15, 9, 0}, 0.25);
  ASSERT_EQ(p.size(), 41u);
  const Eigen::VectorXd raw = planner.features().Raw(p);
  EXPECT_NEAR(raw[kLength], 10.0, 1e-9);
  EXPECT_EQ(raw[kReverseLength], 0.0);
  const Path back = planner.ReedsSheppCurve({15, 9, 0}, {5, 9, 0}, 0.25);  // straight back: reverse
  EXPECT_NEAR(planner.features().Raw(back)[kReverseLength], 10.0, 1e-9);
  EXPECT_EQ(planner.features().Raw(back)[kCusps], 0.0);
}

TEST(ParkingPlanner, PlansACollisionFreePathToTheSpot) {
  const LotPlanner planner(Load("training"));
  PlannerOptions opt;
  opt.algorithm = PlannerAlgorithm::kBitStar;
  opt.iterations = 400;
  const Eigen::VectorXd c = Weights({1, 1, 0.5, 0.1, 0.1, 1, 0.5, 1});
  Result<PlanResult> r = planner.Plan(c, opt);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->status, PlanStatus::kOk) << r->message;
  const Lot& lot = planner.lot();
  EXPECT_EQ(r->path.front().pose, lot.start);
  EXPECT_NEAR(r->path.back().pose.x, lot.goals[0].pose.x, 1e-6);
  EXPECT_NEAR(r->path.back().pose.y, lot.goals[0].pose.y, 1e-6);
  EXPECT_TRUE(planner.PathIsFree(r->path));
  // every sample's footprint checked exactly, too
  for (const PathSample& s : r->path) ASSERT_TRUE(planner.checker().IsFreeExact(s.pose));
  EXPECT_NEAR((r->features - planner.features().Compute(r->path)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(r->cost, c.dot(r->features), 1e-12);
  // the path is at least as long as the unobstructed Reeds–Shepp curve
  const double rs = planner.features().Raw(planner.ReedsSheppCurve(lot.start, lot.goals[0].pose, 0.25))[kLength];
  EXPECT_GE(planner.features().Raw(r->path)[kLength], rs - 1e-6);
  EXPECT_LE(r->iterations, 400);
}

TEST(ParkingPlanner, DeterministicModeIsBitIdentical) {
  const LotPlanner planner(Load("test-aisle"));
  PlannerOptions opt;
  opt.algorithm = PlannerAlgorithm::kBitStar;
  opt.iterations = 300;
  opt.seed = 5;
  const Eigen::VectorXd c = Weights({1, 2, 1, 0.1, 0.1, 1, 0.5, 1});
  Result<PlanResult> a = planner.Plan(c, opt);
  Result<PlanResult> b = planner.Plan(c, opt);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->status, PlanStatus::kOk) << a->message;
  EXPECT_EQ(HashPath(a->path), HashPath(b->path));
  EXPECT_EQ(a->cost, b->cost);
}

TEST(ParkingPlanner, ReverseWeightChangesTheBehindPlan) {
  const LotPlanner planner(Load("test-behind"));
  PlannerOptions opt;
  opt.algorithm = PlannerAlgorithm::kBitStar;
  opt.iterations = 600;
  Result<PlanResult> cheap = planner.Plan(Weights({1, 0, 0, 0, 0, 0.2, 0, 0}), opt);
  opt.iterations = 3000;  // the forward lap round the island takes a longer search
  Result<PlanResult> dear = planner.Plan(Weights({1, 40, 5, 0, 0, 0.2, 0, 0}), opt);
  ASSERT_TRUE(cheap.ok() && dear.ok());
  ASSERT_EQ(cheap->status, PlanStatus::kOk) << cheap->message;
  ASSERT_EQ(dear->status, PlanStatus::kOk) << dear->message;
  std::printf("cheap reverse: len %.2f rev %.2f cusps %.0f | dear: len %.2f rev %.2f cusps %.0f\n",
              cheap->features[kLength] * planner.features().scales().length,
              cheap->features[kReverseLength] * planner.features().scales().length, cheap->features[kCusps] * 10,
              dear->features[kLength] * planner.features().scales().length,
              dear->features[kReverseLength] * planner.features().scales().length, dear->features[kCusps] * 10);
  // cheap reverse: back up ~7 m and turn in (under 25 m); dear: the forward lap (over 60 m)
  EXPECT_GT(cheap->features[kReverseLength] * planner.features().scales().length, 3.0);
  EXPECT_EQ(dear->features[kReverseLength], 0.0);
  EXPECT_LT(cheap->features[kLength] * planner.features().scales().length, 25.0);
  EXPECT_GT(dear->features[kLength] * planner.features().scales().length, 60.0);
}

TEST(ParkingPlanner, UnreachableGoalAndBadInputAreReported) {
  Lot lot = Load("training");
  // wall the goal spot in: a box across the spot's open end (the aisle side)
  const Pose g = lot.goals[0].pose;
  Obstacle wall;
  wall.kind = "barrier";
  wall.box = {{g.x, 24.5}, 0.0, 6.0, 0.4};
  lot.obstacles.push_back(wall);
  ASSERT_TRUE(lot.Validate().ok()) << lot.Validate().error().message;
  const LotPlanner planner(lot);
  PlannerOptions opt;
  opt.algorithm = PlannerAlgorithm::kBitStar;
  opt.iterations = 100;
  Result<PlanResult> r = planner.Plan(Weights({1, 1, 1, 0, 0, 0, 0, 0}), opt);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->status, PlanStatus::kNoPath);
  EXPECT_NE(r->message.find("no collision-free path"), std::string::npos);
  EXPECT_TRUE(r->path.empty());
  EXPECT_FALSE(planner.Plan(Weights({-1, 1, 1, 0, 0, 0, 0, 0}), opt).ok());
  EXPECT_FALSE(planner.Plan(Eigen::VectorXd::Ones(3), opt).ok());
  opt.goal = 4;
  EXPECT_FALSE(planner.Plan(Weights({1, 1, 1, 0, 0, 0, 0, 0}), opt).ok());
}

}  // namespace
}  // namespace apprentice::tasks::parking
