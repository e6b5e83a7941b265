// Hybrid A* in a lot, the centre's distance grid, Maximum Margin Planning's loss and
// loss-augmented planning, and bad input (lots, goals, demonstrations).

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "engine/hash.h"
#include "tests/tasks/parking_lot_test_util.h"
#include "tasks/parking_lot/hybrid_astar.h"
#include "tasks/parking_lot/learning.h"

namespace apprentice::tasks::parking {
namespace {

using test_util::kAssets;
using test_util::Load;
using test_util::Weights;

PlannerOptions Hybrid(int expansions = 20000) {
  PlannerOptions opt;
  opt.algorithm = PlannerAlgorithm::kHybridAStar;
  opt.lattice.expansions = expansions;
  return opt;
}

uint64_t HashPath(const Path& p) {
  engine::Fnv1a hash;
  for (const PathSample& s : p)
    for (double v : {s.pose.x, s.pose.y, s.pose.theta, s.reverse ? 1.0 : 0.0}) hash.AddDouble(v);
  return hash.Value();
}

// a 20 × 10 m lot with nothing in it
Lot EmptyLot() {
  Lot lot;
  lot.name = "empty";
  lot.boundary = {{0, 0}, {20, 0}, {20, 10}, {0, 10}};
  lot.start = {4, 5, 0};
  lot.goals = {{"east", {16, 5, 0}}};
  return lot;
}

TEST(ParkingHybridAStar, PlansACollisionFreeDeterministicPath) {
  const LotPlanner planner(Load("training"));
  const Eigen::VectorXd c = Weights({1, 1, 0.5, 0.1, 0.1, 1, 0.5, 1});
  const PlannerOptions opt = Hybrid();
  Result<PlanResult> r = planner.Plan(c, opt);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->status, PlanStatus::kOk) << r->message;
  const Lot& lot = planner.lot();
  EXPECT_EQ(r->path.front().pose, lot.start);
  EXPECT_EQ(r->path.back().pose, lot.goals[0].pose);
  EXPECT_TRUE(planner.PathIsFree(r->path));
  for (const PathSample& s : r->path) ASSERT_TRUE(planner.checker().IsFreeExact(s.pose));
  EXPECT_NEAR((r->features - planner.features().Compute(r->path)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(r->cost, c.dot(r->features), 1e-12);
  EXPECT_LE(r->iterations, opt.lattice.expansions);
  EXPECT_GT(r->iterations, 0);
  // smoothing only ever lowers the cost below what the search found
  EXPECT_LE(r->cost, r->search_cost + 1e-12);
  Result<PlanResult> again = planner.Plan(c, opt);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(HashPath(r->path), HashPath(again->path));
  EXPECT_EQ(r->iterations, again->iterations);
}

// the lattice's edge costs (with the cusp and curvature-jump terms at every junction) add up to
// the whole-path FeatureMap cost of the path it returns
TEST(ParkingHybridAStar, EdgeCostsSumToTheWholePathCost) {
  const LotPlanner planner(Load("training"));
  PlannerOptions opt = Hybrid();
  opt.shortcut = false;
  opt.goal = 1;  // behind the start: a reverse-in or a lap, cusps and curvature changes either way
  for (const Eigen::VectorXd& c : {Weights({1, 0.2, 0.2, 0.2, 0.2, 3, 1, 0}), Weights({1, 3, 5, 1, 2, 0, 0, 0})}) {
    Result<PlanResult> r = planner.Plan(c, opt);
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->status, PlanStatus::kOk) << r->message;
    EXPECT_NEAR(r->search_cost, r->cost, 1e-9 * r->cost);
    EXPECT_EQ(r->shortcuts, 0);
  }
}

// in an empty lot the straight drive is optimal: 12 m forward, nothing else
TEST(ParkingHybridAStar, StraightAheadInAnEmptyLot) {
  const LotPlanner planner(EmptyLot());
  Result<PlanResult> r = planner.Plan(Weights({1, 1, 1, 0, 0, 0, 0, 0}), Hybrid());
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->status, PlanStatus::kOk) << r->message;
  const Eigen::VectorXd raw = planner.features().Raw(r->path);
  EXPECT_NEAR(raw[kLength], 12.0, 1e-9);
  EXPECT_EQ(raw[kReverseLength], 0.0);
  EXPECT_EQ(raw[kCusps], 0.0);
  EXPECT_EQ(r->iterations, 1);  // the Reeds–Shepp shot from the start is the whole answer
}

// the case: a spot behind the start. Cheap reverse backs in; dear reverse drives the
// forward lap round the island (BIT* needs ~4000 iterations for the lap)
TEST(ParkingHybridAStar, FindsTheForwardLapWhenReverseIsDear) {
  const LotPlanner planner(Load("test-behind"));
  const double L = planner.features().scales().length;
  Result<PlanResult> cheap = planner.Plan(Weights({1, 0, 0, 0, 0, 0.2, 0, 0}), Hybrid());
  Result<PlanResult> dear = planner.Plan(Weights({1, 40, 5, 0, 0, 0.2, 0, 0}), Hybrid());
  ASSERT_TRUE(cheap.ok() && dear.ok());
  ASSERT_EQ(cheap->status, PlanStatus::kOk) << cheap->message;
  ASSERT_EQ(dear->status, PlanStatus::kOk) << dear->message;
  EXPECT_GT(cheap->features[kReverseLength] * L, 3.0);
  EXPECT_LT(cheap->features[kLength] * L, 25.0);
  EXPECT_EQ(dear->features[kReverseLength], 0.0);
  EXPECT_GT(dear->features[kLength] * L, 60.0);
}

TEST(ParkingHybridAStar, BudgetsAreRespected) {
  const LotPlanner planner(Load("test-behind"));
  const Eigen::VectorXd c = Weights({1, 40, 5, 0, 0, 0.2, 0, 0});
  // the expansion budget is exact (deterministic): 50, and without a path 3 more budgets of 50
  Result<PlanResult> r = planner.Plan(c, Hybrid(50));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->status, PlanStatus::kNoPath);  // the lap is not found in 200 expansions
  EXPECT_EQ(r->iterations, 200);
  EXPECT_NE(r->message.find("within 200 hybrid-A* expansions"), std::string::npos) << r->message;
  PlannerOptions one = Hybrid(50);
  one.extra_budgets = 0;
  r = planner.Plan(c, one);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->iterations, 50);
  // the time budget: 0.05 s asked, generous slack for a loaded machine
  PlannerOptions timed = Hybrid(100000000);
  timed.time_limit = 0.05;
  const auto t0 = std::chrono::steady_clock::now();
  r = planner.Plan(c, timed);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(r.ok());
  EXPECT_LT(wall, 1.0);
  EXPECT_LT(r->iterations, 100000000);
}

TEST(ParkingHybridAStar, UnreachableGoalIsReportedAtOnce) {
  Lot lot = Load("training");
  const Pose g = lot.goals[0].pose;
  Obstacle wall;
  wall.kind = "barrier";
  wall.box = {{g.x, 24.5}, 0.0, 6.0, 0.4};
  lot.obstacles.push_back(wall);
  ASSERT_TRUE(lot.Validate().ok());
  const LotPlanner planner(lot);
  for (PlannerAlgorithm a : {PlannerAlgorithm::kHybridAStar, PlannerAlgorithm::kBitStar}) {
    PlannerOptions opt = Hybrid();
    opt.algorithm = a;
    Result<PlanResult> r = planner.Plan(Weights({1, 1, 1, 0, 0, 0, 0, 0}), opt);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->status, PlanStatus::kNoPath);
    EXPECT_EQ(r->iterations, 0);
    EXPECT_NE(r->message.find("goal 0 \"north-6\": the goal is unreachable"), std::string::npos) << r->message;
  }
  // the other goal is still reachable
  PlannerOptions opt = Hybrid();
  opt.goal = 1;
  Result<PlanResult> r = planner.Plan(Weights({1, 1, 1, 0, 0, 0, 0, 0}), opt);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->status, PlanStatus::kOk) << r->message;
}

TEST(ParkingHybridAStar, ExhaustedLatticeSaysSo) {
  // a corridor 3 m wide and 9 m long, the car facing its end wall with the goal turned round:
  // the centre can reach the goal, but no sequence of primitives can turn the car in it
  Lot lot;
  lot.boundary = {{0, 0}, {9, 0}, {9, 3}, {0, 3}};
  lot.start = {3.0, 1.5, 0};
  lot.goals = {{"turned", {6.0, 1.5, std::numbers::pi}}};
  ASSERT_TRUE(lot.Validate().ok()) << lot.Validate().error().message;
  const LotPlanner planner(lot);
  Result<PlanResult> r = planner.Plan(Weights({1, 1, 1, 0, 0, 0, 0, 0}), Hybrid());
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->status, PlanStatus::kNoPath);
  EXPECT_NE(r->message.find("the goal is unreachable (hybrid A* searched all"), std::string::npos) << r->message;
  EXPECT_LT(r->iterations, 20000);
}

TEST(ParkingCentreGrid, LowerBoundInOpenSpace) {
  const LotPlanner planner(EmptyLot());
  const CentreDistanceGrid& grid = planner.GoalDistance(0);
  // along the axis the octile distance is exact on the grid: 12 m, shown as 12/1.0824 − 2·0.2√2
  const double axis = grid.LowerBound({4, 5});
  EXPECT_NEAR(axis, 12.0 * std::cos(std::numbers::pi / 8) - 0.4 * std::numbers::sqrt2, 1e-9);
  // never above the Euclidean distance, at any angle
  for (double x = 1.5; x < 19; x += 0.7)
    for (double y = 1.5; y < 9; y += 0.45) EXPECT_LE(grid.LowerBound({x, y}), std::hypot(x - 16, y - 5) + 1e-9);
  EXPECT_FALSE(grid.Unreachable({4, 5}));
  EXPECT_TRUE(grid.Unreachable({0.2, 0.2}));  // in the corner: the centre is never there
}

TEST(ParkingMmp, DemonstrationLossCountsMetresOffTheBand) {
  const LotPlanner planner(EmptyLot());
  Path demo;
  for (int i = 0; i <= 40; ++i) demo.push_back({{2.0 + 0.4 * i, 5.0, 0.0}, false});  // y = 5, x 2..18
  const DemonstrationLoss loss(planner.features(), planner.checker().field(), demo, 1.5);
  const double L = planner.features().scales().length;  // 30
  EXPECT_EQ(loss.Compute(demo), 0.0);
  Path off;
  for (int i = 0; i <= 20; ++i) off.push_back({{4.0 + 0.5 * i, 8.0, 0.0}, false});  // 10 m at 3 m off
  EXPECT_NEAR(loss.Compute(off), 10.0 / L, 1e-12);
  Path near;
  for (int i = 0; i <= 20; ++i) near.push_back({{4.0 + 0.5 * i, 6.0, 0.0}, false});  // 1 m off: in the band
  EXPECT_EQ(loss.Compute(near), 0.0);
}

// MMP's loss-augmented plan: it leaves the demonstration, and its augmented cost is below the
// plain plan's augmented cost by at least the loss weight times the extra loss it collects
TEST(ParkingMmp, LossAugmentedPlanLeavesTheDemonstration) {
  const Lot lot = Load("training");
  const LotPlanner lp(lot);
  const auto demos = LoadDemonstrations(kAssets + "demos-reverse.json", lot);
  ASSERT_TRUE(demos.ok()) << demos.error().message;
  ParkingLotPlanner planner(lp, Hybrid());
  std::stop_source stop;
  const Eigen::VectorXd w = -StyleCost("reverse");
  EXPECT_FALSE(planner.SolveLossAugmented(w, Eigen::VectorXd(), stop.get_token()).ok());  // no demonstrations yet
  ASSERT_TRUE(planner.SetDemonstrations(*demos).ok());
  const double l = 0.9;  // ℓ: a metre off the demonstration pays back 90 % of its length cost
  Result<learners::BestResponse> aug = planner.SolveLossAugmented(w, Eigen::VectorXd::Constant(1, l), stop.get_token());
  ASSERT_TRUE(aug.ok()) << aug.error().message;
  Result<learners::BestResponse> plain = planner.Solve(w, stop.get_token());
  ASSERT_TRUE(plain.ok());
  // the plain plan, measured by the same loss
  const auto& behaviours = planner.Behaviours();
  const PlannedBehaviour& pb = behaviours.back();
  const PlannedBehaviour& ab = behaviours[behaviours.size() - 2];
  double plain_loss = 0.0;  // the mean over the two goals
  for (int g = 0; g < 2; ++g) {
    const DemonstrationLoss l(lp.features(), lp.checker().field(), (*demos)[static_cast<size_t>(g)].ToPath(), 1.5);
    plain_loss += 0.5 * l.Compute(pb.plans[static_cast<size_t>(g)].path);
  }
  EXPECT_GT(aug->loss, l * plain_loss + 0.01);  // it collects more loss
  // augmented cost c·μ − ℓ·loss (the same c: w's length weight 1 is above ℓ + 1e-3); aug->loss is ℓ·loss
  const Eigen::VectorXd c = StyleCost("reverse");
  EXPECT_EQ(ab.cost, c);
  const double aug_cost = c.dot(aug->mu) - aug->loss;
  const double plain_aug_cost = c.dot(plain->mu) - l * plain_loss;
  // under c − ℓ·loss it beats the plain plan by at least ℓ × the extra loss it collects minus
  // what it pays in c for it: aug_cost ≤ plain_aug_cost, i.e. c·μ_aug − c·μ_plain ≤ ℓ(L_aug − L_plain)
  EXPECT_LE(aug_cost, plain_aug_cost);
  EXPECT_LE(c.dot(aug->mu) - c.dot(plain->mu), aug->loss - l * plain_loss);
  EXPECT_GE(c.dot(aug->mu), c.dot(plain->mu) - 1e-12);  // …and pays for its loss in c
  EXPECT_NEAR(aug->value, w.dot(aug->mu) + aug->loss, 1e-12);
  EXPECT_FALSE(planner.SolveLossAugmented(w, Eigen::VectorXd::Ones(3), stop.get_token()).ok());
}

// bad input: each a one-line message naming the element and what is wrong
TEST(ParkingBadInput, LotsGoalsAndDemonstrations) {
  Lot empty = EmptyLot();
  empty.boundary = {{0, 0}, {20, 0}};
  EXPECT_NE(empty.Validate().error().message.find("the lot is empty"), std::string::npos);
  empty.boundary = {{0, 0}, {10, 0}, {20, 0}};
  EXPECT_NE(empty.Validate().error().message.find("the lot is empty: its boundary encloses no area"), std::string::npos);
  Lot no_obstacles = EmptyLot();
  EXPECT_TRUE(no_obstacles.Validate().ok());

  Lot blocked = EmptyLot();
  Obstacle pillar;
  pillar.kind = "pillar";
  pillar.box = {{16, 5}, 0.0, 1.0, 1.0};
  blocked.obstacles.push_back(pillar);
  const std::string m = blocked.Validate().error().message;
  EXPECT_NE(m.find("goal 0 \"east\" at (16.00, 5.00) is inside obstacle 0 (pillar)"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos);

  const Lot lot = Load("training");
  const CollisionChecker checker(lot);
  auto demos = LoadDemonstrations(kAssets + "demos-sloppy.json", lot);
  ASSERT_TRUE(demos.ok());
  EXPECT_TRUE(ValidateDemonstrations(checker, *demos).ok()) << ValidateDemonstrations(checker, *demos).error().message;
  Demonstration off = (*demos)[0];
  off.samples[5].pose = {0.5, 15.0, std::numbers::pi / 2};  // half off the west edge
  std::string msg = ValidateDemonstration(checker, off, 0).error().message;
  EXPECT_NE(msg.find("demonstration 0 (sloppy, goal 0): sample 5 at t = 0.50 s, car at (0.50, 15.00) leaves the lot"),
            std::string::npos)
      << msg;
  Demonstration hit = (*demos)[0];
  hit.samples[7].pose = {20.0, 15.0, 0.0};  // on the island
  msg = ValidateDemonstration(checker, hit, 3).error().message;
  EXPECT_NE(msg.find("demonstration 3 (sloppy, goal 0): sample 7"), std::string::npos) << msg;
  EXPECT_NE(msg.find("collides: the car overlaps obstacle"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(island)"), std::string::npos) << msg;
  Demonstration flagged = (*demos)[1];
  flagged.samples[2].collision = true;
  EXPECT_NE(ValidateDemonstration(checker, flagged, 1).error().message.find("the recording flags a collision"),
            std::string::npos);
  Demonstration wrong_goal = (*demos)[0];
  wrong_goal.goal = 7;
  EXPECT_NE(ValidateDemonstration(checker, wrong_goal, 0).error().message.find("has no goal 7"), std::string::npos);
}

}  // namespace
}  // namespace apprentice::tasks::parking
