// The three driving styles as behaviours (issue 17): the path summary the style table reports,
// spots parked either way round, the grid picture, and the styles learned by Maximum Margin
// Planning showing their behaviour in a test lot where the initial weights do not.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "engine/file_io.h"
#include "tasks/parking_lot/learning.h"
#include "tasks/parking_lot/style_grid.h"
#include "tests/tasks/parking_lot_test_util.h"

namespace apprentice::tasks::parking {
namespace {

using test_util::kAssets;
using test_util::Load;

// a 30 × 12 m lot with nothing in it, the spot 15 m ahead, its nose-first pose facing back west
Lot OpenLot() {
  Lot lot;
  lot.name = "open";
  lot.boundary = {{0, 0}, {30, 0}, {30, 12}, {0, 12}};
  lot.start = {5, 6, 0};
  lot.goals = {{"west-facing", {20, 6, std::numbers::pi}}};
  return lot;
}

TEST(ParkingStyles, SummaryOfAHandMadePath) {
  Lot lot = OpenLot();  // 6 m tall, so the car on y = 3 is nearer the boundary than the field's cap
  lot.boundary = {{0, 0}, {30, 0}, {30, 6}, {0, 6}};
  lot.start = {5, 3, 0};
  lot.goals = {{"west-facing", {20, 3, std::numbers::pi}}};
  const LotPlanner planner(lot);
  Path p;
  for (int i = 0; i <= 20; ++i) p.push_back({{5.0 + 0.5 * i, 3.0, 0.0}, false});  // 10 m forward east
  for (int i = 1; i <= 8; ++i) p.push_back({{15.0 - 0.5 * i, 3.0, 0.0}, true});    // 4 m back west
  const PathSummary s = Summarise(planner.features(), p, lot.goals[0].pose);
  EXPECT_NEAR(s.length, 14.0, 1e-12);
  EXPECT_NEAR(s.reverse_share, 4.0 / 14.0, 1e-12);
  EXPECT_EQ(s.cusps, 1);
  EXPECT_EQ(s.against_share, 0.0);  // no lanes
  // the car (1.9 m wide) on y = 3 in a 6 m tall lot: 3 − 0.95 from the boundary, up to the
  // distance field's grid
  EXPECT_NEAR(s.min_clearance, 3.0 - 0.95, 0.15);
  EXPECT_TRUE(s.rear_first);  // it ends facing east, the spot's nose-first pose faces west
}

// either_end: the spot 15 m ahead whose nose-first pose faces back at the car is parked by
// driving straight in (rear first); nose first only, the car must turn round first
TEST(ParkingStyles, EitherEndParksRearFirstWhenThatIsShorter) {
  const LotPlanner planner(OpenLot());
  Eigen::VectorXd c = Eigen::VectorXd::Zero(kNumFeatures);
  c[kLength] = 1.0;
  PlannerOptions opt;
  opt.lattice.expansions = 3000;
  Result<PlanResult> nose = planner.Plan(c, opt);
  opt.either_end = true;
  Result<PlanResult> either = planner.Plan(c, opt);
  ASSERT_TRUE(nose.ok() && either.ok());
  ASSERT_EQ(nose->status, PlanStatus::kOk) << nose->message;
  ASSERT_EQ(either->status, PlanStatus::kOk) << either->message;
  const Pose goal = OpenLot().goals[0].pose;
  const PathSummary n = Summarise(planner.features(), nose->path, goal);
  const PathSummary e = Summarise(planner.features(), either->path, goal);
  EXPECT_FALSE(n.rear_first);
  EXPECT_GT(n.length, 17.0);  // a turn round
  EXPECT_TRUE(e.rear_first);
  EXPECT_NEAR(e.length, 15.0, 0.3);
  EXPECT_NEAR(either->path.back().pose.x, 20.0, 1e-9);
  EXPECT_NEAR(std::cos(either->path.back().pose.theta), 1.0, 1e-9);
}

TEST(ParkingStyles, GridPictureIsOnePng) {
  const Lot lot = OpenLot();
  const std::string path = (std::filesystem::temp_directory_path() / "parking-style-grid-test.png").string();
  Path p;
  for (int i = 0; i <= 20; ++i) p.push_back({{5.0 + 0.5 * i, 6.0, 0.0}, false});
  std::vector<StyleGridTile> tiles(2, StyleGridTile{&lot, {p}, "10 m"});
  EXPECT_FALSE(WriteStyleGridPng(path, "t", {"a", "b"}, {"x", "y"}, tiles).ok());  // 2 tiles for 2 × 2
  ASSERT_TRUE(WriteStyleGridPng(path, "t", {"a"}, {"x", "y"}, tiles, 200).ok());
  Result<std::string> bytes = engine::ReadFileBounded(path);
  ASSERT_TRUE(bytes.ok());
  ASSERT_GT(bytes->size(), 24u);
  EXPECT_EQ(bytes->substr(1, 3), "PNG");
  // the IHDR width: the label column + 2 tiles of 200 px and their gaps
  const auto u = [&](size_t i) { return static_cast<uint32_t>(static_cast<unsigned char>((*bytes)[i])); };
  EXPECT_EQ((u(16) << 24) | (u(17) << 16) | (u(18) << 8) | u(19), 130u + 2 * (200u + 8u));
  std::filesystem::remove(path);
}

// Maximum Margin Planning across both training lots learns each style so that its plan in
// test-behind (the spot behind the start, a one-way loop) shows the style: nice drives the forward
// lap with the lanes, sloppy turns round with cusps and drives against the loop, reverse backs into
// the spot keeping its distance from the parked cars. The initial weights (length only, the
// projection of 0) go through the same check and must NOT pass it, so learning makes the style, not
// the prior. They back into the spot too, but they scrape a parked car (0.04 m), which the reverse
// style's hidden cost does not do. AdaGrad's per-feature steps (MmpOptions::per_feature_steps):
// with the plain α_t = r/√t step, the curvature-change feature owns the first large step and MMP
// keeps w₀ (docs/workbench-parking.md). Runs about 4 minutes in Release; left out under ASan.
struct StyleCheck {
  double reverse_share = 0, against_share = 0, min_clearance = 0;
  bool rear_first = false;
};

StyleCheck PlanBehind(const LotPlanner& behind, const Eigen::VectorXd& w, const StyleExperimentOptions& opt) {
  ParkingLotPlanner planner(behind, opt.test_planner);
  Result<PlannedBehaviour> b = planner.PlanAll(CostFromReward(w));
  EXPECT_TRUE(b.ok()) << b.error().message;
  if (!b.ok()) return {};
  const PathSummary s = Summarise(behind.features(), b->plans[0].path, behind.lot().goals[0].pose);
  return {s.reverse_share, s.against_share, s.min_clearance, s.rear_first};
}

bool ShowsStyle(const std::string& style, const StyleCheck& c) {
  // nice: forward with the lanes; a jog of under 2 % of the path in reverse (the lattice's way round
  // a tight corner) is still forward driving
  if (style == "nice") return c.reverse_share < 0.02 && c.against_share < 0.05;
  if (style == "sloppy") return c.against_share > 0.3 && c.reverse_share < 0.5;
  return c.rear_first && c.reverse_share > 0.7 && c.min_clearance >= 0.25;  // reverse
}

TEST(ParkingStyles, MmpLearnsEachStyleTheInitialWeightsDoNotShow) {
  const LotPlanner training(Load("training"));
  const LotPlanner training2(Load("training-2"));
  const LotPlanner behind(Load("test-behind"));
  StyleExperimentOptions opt;
  opt.learner = StyleLearner::kMmp;
  opt.learner_iterations = 40;
  opt.learn_planner.lattice.expansions = 3000;  // the learner's budget; test-behind is planned with 5000
  opt.mmp_rate = 0.3;
  opt.mmp_per_feature_steps = true;
  const Eigen::VectorXd w0 = MmpFeasibleRewards(opt.mmp_loss)(Eigen::VectorXd::Zero(kNumFeatures));
  const StyleCheck initial = PlanBehind(behind, w0, opt);
  EXPECT_TRUE(initial.rear_first);         // the initial weights back in too ...
  EXPECT_LT(initial.min_clearance, 0.1);   // ... scraping a parked car
  for (const std::string style : {"nice", "sloppy", "reverse"}) {
    SCOPED_TRACE(style);
    auto d1 = LoadDemonstrations(kAssets + "demos-" + style + ".json", training.lot());
    auto d2 = LoadDemonstrations(kAssets + "demos-" + style + "-training-2.json", training2.lot());
    ASSERT_TRUE(d1.ok() && d2.ok());
    Result<StyleReport> r = LearnStyleMmp({{&training, *d1}, {&training2, *d2}}, style, {}, opt);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_LE(r->weights.maxCoeff(), 0.0);      // feasible: every feature a cost
    EXPECT_GT((r->weights - w0).norm(), 0.05);  // MMP moved w
    EXPECT_FALSE(ShowsStyle(style, initial)) << "the initial weights already show it";
    const StyleCheck learned = PlanBehind(behind, r->weights, opt);
    EXPECT_TRUE(ShowsStyle(style, learned)) << "w = " << r->weights.transpose() << "; reverse " << learned.reverse_share
                                            << ", against " << learned.against_share << ", clearance "
                                            << learned.min_clearance << (learned.rear_first ? ", rear first" : ", nose first");
  }
}

}  // namespace
}  // namespace apprentice::tasks::parking
