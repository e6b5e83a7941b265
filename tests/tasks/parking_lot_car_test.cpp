// The parking lot's Box2D car, demonstrations, scripted drivers and the learners' planner.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "tasks/parking_lot/car.h"
#include "tasks/parking_lot/learning.h"

namespace apprentice::tasks::parking {
namespace {

constexpr double kPi = std::numbers::pi;
const std::string kAssets = APPRENTICE_ASSETS_DIR "/parking_lot/";

// 60 × 40 m, empty but for a wall across x = 40
Lot OpenLot(bool wall) {
  Lot lot;
  lot.name = "open";
  lot.boundary = {{0, 0}, {60, 0}, {60, 40}, {0, 40}};
  if (wall) {
    Obstacle w;
    w.kind = "wall";
    w.box = {{40, 20}, 0.0, 1.0, 30.0};
    lot.obstacles.push_back(w);
  }
  lot.start = {10, 20, 0};
  lot.goals.push_back({"g", {30, 20, 0}});
  return lot;
}

TEST(ParkingCar, TriangulatesAConcavePolygon) {
  const std::vector<Vec2> c_shape{{0, 0}, {6, 0}, {6, 1}, {1, 1}, {1, 5}, {6, 5}, {6, 6}, {0, 6}};
  const auto tris = Triangulate(c_shape);
  ASSERT_EQ(tris.size(), 6u);
  double area = 0.0;
  for (const auto& t : tris) {
    const double a2 = (t[1] - t[0]).x() * (t[2] - t[0]).y() - (t[1] - t[0]).y() * (t[2] - t[0]).x();
    EXPECT_GT(a2, 0.0);
    area += 0.5 * a2;
  }
  EXPECT_NEAR(area, 0.5 * SignedArea2(c_shape), 1e-12);  // 6 + 4 + 6 = 16
  EXPECT_NEAR(area, 16.0, 1e-12);
}

TEST(ParkingCar, DrivesForwardReversesAndTurnsAtTheMinimumRadius) {
  const Lot lot = OpenLot(false);
  CarSim sim(lot);
  CarControls c;
  c.throttle = 1.0;
  for (int i = 0; i < 60; ++i) sim.Step(c);
  // 6000 N / 1500 kg = 4 m/s² less 200 N drag (0.133 m/s²) for 1 s: v ≈ 3.87 m/s, no lateral drift
  EXPECT_NEAR(sim.speed(), 3.867, 0.02);
  EXPECT_NEAR(sim.pose().y, 20.0, 1e-4);
  EXPECT_NEAR(sim.pose().theta, 0.0, 1e-6);
  EXPECT_NEAR(sim.pose().x, 10.0 + 0.5 * 3.867, 0.05);
  // full brake stops it and never rolls it backwards
  c = {};
  c.brake = 1.0;
  for (int i = 0; i < 60; ++i) sim.Step(c);
  EXPECT_NEAR(sim.speed(), 0.0, 1e-6);
  // reverse gear moves backwards
  const double x0 = sim.pose().x;
  c = {};
  c.throttle = 0.5;
  c.reverse = true;
  for (int i = 0; i < 60; ++i) sim.Step(c);
  EXPECT_LT(sim.speed(), -0.5);
  EXPECT_LT(sim.pose().x, x0 - 0.3);
  EXPECT_FALSE(sim.ever_collided());

  // full lock at a steady speed: heading changes by distance / ρ
  CarSim turn(lot);
  c = {};
  c.throttle = 1.0;
  while (turn.speed() < 2.0) turn.Step(c);
  const Pose p0 = turn.pose();
  double travelled = 0.0, heading = 0.0;
  c.throttle = 0.05;  // about balances the drag
  c.steer = 1.0;
  for (int i = 0; i < 60; ++i) {
    const Pose a = turn.pose();
    turn.Step(c);
    travelled += std::hypot(turn.pose().x - a.x, turn.pose().y - a.y);
    heading += WrapAngle(turn.pose().theta - a.theta);
  }
  EXPECT_GT(travelled, 1.5);
  EXPECT_NEAR(heading / travelled, 1.0 / lot.car.min_turn_radius, 0.01);
  EXPECT_GT(turn.pose().y, p0.y);  // left
}

TEST(ParkingCar, CollidesWithObstaclesAndTheBoundary) {
  CarSim sim(OpenLot(true));
  CarControls c;
  c.throttle = 1.0;
  for (int i = 0; i < 600; ++i) sim.Step(c);
  EXPECT_TRUE(sim.ever_collided());
  EXPECT_LT(sim.pose().x, 39.5 - 2.25 + 0.05);  // stopped by the wall's face at x = 39.5
  CarSim out(OpenLot(false));
  for (int i = 0; i < 900; ++i) out.Step(c);
  EXPECT_TRUE(out.ever_collided());
  EXPECT_LT(out.pose().x, 60.0 - 2.25 + 0.05);  // the boundary holds
}

TEST(ParkingCar, ScriptedDriverFollowsAReferenceDeterministically) {
  const Lot lot = OpenLot(false);
  const LotPlanner planner(lot);
  // forward 12 m, then a Reeds–Shepp manoeuvre to a pose behind and to the left (with reverse)
  Path ref = planner.ReedsSheppCurve(lot.start, {22, 20, 0}, 0.25);
  const Path back = planner.ReedsSheppCurve({22, 20, 0}, {16, 24, kPi / 2}, 0.25);
  ref.insert(ref.end(), back.begin() + 1, back.end());
  const Demonstration a = DriveAlong(lot, ref, "test", 0);
  const Demonstration b = DriveAlong(lot, ref, "test", 0);
  EXPECT_TRUE(a.reached_goal);
  EXPECT_FALSE(a.Collided());
  EXPECT_EQ(HashDemonstration(a), HashDemonstration(b));
  EXPECT_EQ(a.samples.size(), b.samples.size());
  // 10 Hz recording
  EXPECT_NEAR(a.samples[1].t - a.samples[0].t, 0.1, 1e-9);
  const Pose end = a.samples.back().pose;
  EXPECT_NEAR(end.x, 16.0, 0.4);
  EXPECT_NEAR(end.y, 24.0, 0.4);
  EXPECT_NEAR(WrapAngle(end.theta - kPi / 2), 0.0, 0.15);
  // the driven path's features resemble the reference's
  const Eigen::VectorXd driven = planner.features().Raw(a.ToPath());
  const Eigen::VectorXd wanted = planner.features().Raw(ref);
  EXPECT_NEAR(driven[kLength], wanted[kLength], 0.1 * wanted[kLength]);
  EXPECT_NEAR(driven[kReverseLength], wanted[kReverseLength], 0.15 * wanted[kReverseLength] + 0.3);
  EXPECT_EQ(driven[kCusps], wanted[kCusps]);
}

TEST(ParkingDemonstrations, ShippedStylesLoadAndDiffer) {
  const Lot lot = *LoadLot(kAssets + "training.json");
  const DistanceField field(lot, 0.2);
  const FeatureMap map(lot, field);
  std::map<std::string, Eigen::VectorXd> mu;
  for (const std::string& style : StyleNames()) {
    Result<std::vector<Demonstration>> demos = LoadDemonstrations(kAssets + "demos-" + style + ".json", lot);
    ASSERT_TRUE(demos.ok()) << demos.error().message;
    ASSERT_EQ(demos->size(), lot.goals.size());
    for (const Demonstration& d : *demos) {
      EXPECT_TRUE(d.reached_goal) << style;
      EXPECT_EQ(d.style, style);
    }
    mu[style] = DemonstrationFeatures(map, *demos);
  }
  // nice never reverses (a lap to the spot behind); the others back into it
  EXPECT_EQ(mu["nice"][kReverseLength], 0.0);
  EXPECT_GT(mu["reverse"][kReverseLength], 0.02);
  EXPECT_GT(mu["nice"][kLength], mu["sloppy"][kLength]);
  EXPECT_GT(mu["sloppy"][kAgainstLane], 100 * mu["nice"][kAgainstLane]);  // backs up against the loop
}

// determinism end to end: planning (seeded, iteration-bounded) and driving (Box2D) regenerate the
// shipped recording bit for bit
TEST(ParkingDemonstrations, ShippedRecordingRegeneratesBitIdentically) {
  const Lot lot = *LoadLot(kAssets + "training.json");
  // the README's recording: hybrid A*, 3 steers, 20000 expansions, the car grown by 0.3 m for
  // planning, spots either way round, driven in the real lot
  const LotPlanner planner(WithCarMargin(lot, 0.3));
  PlannerOptions opt;
  opt.algorithm = PlannerAlgorithm::kHybridAStar;
  opt.lattice.steers = 3;
  opt.lattice.expansions = 20000;
  opt.either_end = true;
  Result<std::vector<Demonstration>> fresh = RecordStyle(planner, "reverse", opt, &lot);
  ASSERT_TRUE(fresh.ok()) << fresh.error().message;
  const auto shipped = LoadDemonstrations(kAssets + "demos-reverse.json", lot);
  ASSERT_TRUE(shipped.ok());
  ASSERT_EQ(fresh->size(), shipped->size());
  for (size_t i = 0; i < fresh->size(); ++i)
    EXPECT_EQ(HashDemonstration((*fresh)[i]), HashDemonstration((*shipped)[i])) << "goal " << i;
}

TEST(ParkingDemonstrations, FilesRoundTripAndRejectLeavingTheLot) {
  const Lot lot = OpenLot(false);
  Demonstration d;
  d.style = "human";
  d.samples = {{0.0, {10, 20, 0}, 0, {}, false}, {0.1, {10.3, 20, 0.01}, 3, {1, 0, 0.2, false}, true}};
  const std::string path = (std::filesystem::temp_directory_path() / "parking_demo_test.json").string();
  ASSERT_TRUE(SaveDemonstrations(path, lot.name, {d}).ok());
  Result<std::vector<Demonstration>> back = LoadDemonstrations(path, lot);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(HashDemonstration((*back)[0]), HashDemonstration(d));
  EXPECT_TRUE((*back)[0].Collided());
  d.samples[1].pose.x = 70;  // off the 60 m lot
  ASSERT_TRUE(SaveDemonstrations(path, lot.name, {d}).ok());
  back = LoadDemonstrations(path, lot);
  ASSERT_FALSE(back.ok());
  EXPECT_NE(back.error().message.find("/demonstrations/0/samples/1"), std::string::npos) << back.error().message;
  EXPECT_NE(back.error().message.find("leaves the lot"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(ParkingLearning, PlannerInterfaceMatchesDirectPlanning) {
  const Lot lot = *LoadLot(kAssets + "training.json");
  const LotPlanner lp(lot);
  PlannerOptions opt;
  opt.algorithm = PlannerAlgorithm::kBitStar;
  opt.iterations = 1000;
  ParkingLotPlanner planner(lp, opt);
  EXPECT_EQ(planner.NumFeatures(), kNumFeatures);
  EXPECT_TRUE(planner.Scaled());
  const Eigen::VectorXd c = StyleCost("sloppy");
  std::stop_source stop;
  Result<learners::BestResponse> br = planner.Solve(-c, stop.get_token());
  ASSERT_TRUE(br.ok()) << br.error().message;
  Result<PlannedBehaviour> direct = planner.PlanAll(c);
  ASSERT_TRUE(direct.ok());
  EXPECT_EQ((br->mu - direct->mu).norm(), 0.0);  // deterministic planning, same cost
  EXPECT_NEAR(br->value, -c.dot(br->mu), 1e-12);
  Result<Eigen::VectorXd> ev = planner.Evaluate(*br->policy);
  ASSERT_TRUE(ev.ok());
  EXPECT_EQ((*ev - br->mu).norm(), 0.0);
  // the mean over the lot's two goals
  EXPECT_NEAR((direct->mu - 0.5 * (direct->plans[0].features + direct->plans[1].features)).norm(), 0.0, 1e-15);
  // a positive reward weight becomes a zero cost (length floored)
  Eigen::VectorXd w = -c;
  w[kLength] = 0.5;
  w[kCusps] = 0.3;
  const Eigen::VectorXd cw = CostFromReward(w);
  EXPECT_EQ(cw[kLength], 1e-3);
  EXPECT_EQ(cw[kCusps], 0.0);
  EXPECT_EQ(cw[kReverseLength], c[kReverseLength]);
  EXPECT_FALSE(planner.SolveLossAugmented(w, Eigen::VectorXd(), stop.get_token()).ok());
}

// projection (Abbeel & Ng) with the README run's budget: learned from "nice", the plan in
// test-behind drives the forward lap; the length-only cost (what a learner starts from) reverses
// there, so the check fails without learning. The other styles are checked through MMP in
// parking_lot_styles_test.cpp.
TEST(ParkingLearning, NiceStyleDrivesTheLapWhereLengthOnlyReverses) {
  const Lot training_lot = *LoadLot(kAssets + "training.json");
  const LotPlanner training(training_lot);
  const LotPlanner behind(*LoadLot(kAssets + "test-behind.json"));
  StyleExperimentOptions opt;
  opt.learn_planner.algorithm = PlannerAlgorithm::kBitStar;
  opt.test_planner.algorithm = PlannerAlgorithm::kBitStar;
  opt.learner_iterations = 20;
  opt.learn_planner.iterations = 1500;
  opt.test_planner.iterations = 4000;
  const auto demos = LoadDemonstrations(kAssets + "demos-nice.json", training_lot);
  ASSERT_TRUE(demos.ok());
  Result<StyleReport> r = LearnStyle(training, "nice", *demos, {&behind}, opt);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->tests.size(), 1u);
  ASSERT_TRUE(r->tests[0].learned.ok()) << r->tests[0].learned.error().message;
  EXPECT_EQ(r->iterations, 20);
  const Eigen::VectorXd nice = r->tests[0].learned->mu;
  EXPECT_EQ(nice[kReverseLength], 0.0);
  Eigen::VectorXd length_only = Eigen::VectorXd::Zero(kNumFeatures);
  length_only[kLength] = 1.0;
  ParkingLotPlanner tp(behind, opt.test_planner);
  Result<PlannedBehaviour> initial = tp.PlanAll(length_only);
  ASSERT_TRUE(initial.ok()) << initial.error().message;
  EXPECT_GT(initial->mu[kReverseLength] / initial->mu[kLength], 0.3);
  EXPECT_GT(nice[kLength], 2 * initial->mu[kLength]);
}

}  // namespace
}  // namespace apprentice::tasks::parking
