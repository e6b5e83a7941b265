// The parking lot through the learner registry: what it offers (no MDP, no MWAL, MMP on its own
// path-level loss), and MMP built by the registry's factory on the parking planner running
// exactly as the hand-built learner of the style experiment (ParkingMmpOptions, loss {ℓ}).

#include <gtest/gtest.h>

#include "engine/learners/mmp.h"
#include "engine/learners/registry.h"
#include "tasks/parking_lot/learning.h"
#include "tests/tasks/parking_lot_test_util.h"

namespace apprentice::tasks::parking {
namespace {

using test_util::kAssets;
using test_util::Load;

TEST(ParkingRegistry, OffersProjectionMaxMarginAndMmpWithTheStyleExperimentsDefaults) {
  const std::vector<learners::LearnerInfo> offered = ParkingOfferedLearners();
  std::vector<std::string> ids;
  for (const auto& info : offered) ids.push_back(info.id);
  // then behavioural cloning and the DAgger family, which drive the lot's Environment
  EXPECT_EQ(ids, (std::vector<std::string>{"projection", "max-margin", "mmp", "bc", "dagger", "hg-dagger",
                                           "ensemble-dagger", "safe-dagger", "thrifty-dagger"}));
  const learners::LearnerInfo& mmp = offered[2];
  const StyleExperimentOptions style;
  ASSERT_NE(mmp.Param("loss"), nullptr);
  EXPECT_EQ(mmp.Param("loss")->default_value, style.mmp_loss);
  EXPECT_EQ(mmp.Param("rate")->default_value, style.mmp_rate);
  EXPECT_EQ(mmp.Param("lambda")->default_value, style.mmp_regularization);
  EXPECT_NE(mmp.description.find("driving off the demonstrated path"), std::string::npos);
  // the engine's own MMP is untouched (the gridworld's defaults)
  EXPECT_EQ(learners::FindLearner("mmp")->Param("rate")->default_value, 0.1);
  EXPECT_EQ(learners::FindLearner("mmp")->Param("loss"), nullptr);
}

TEST(ParkingRegistry, MmpThroughTheRegistryRunsAsTheStyleExperimentsMmp) {
  const LotPlanner lp(Load("training"));
  const auto demos = LoadDemonstrations(kAssets + "demos-reverse.json", lp.lot());
  ASSERT_TRUE(demos.ok()) << demos.error().message;
  PlannerOptions po;
  po.lattice.expansions = 4000;  // a small budget keeps the test short
  const Eigen::VectorXd mu = DemonstrationFeatures(lp.features(), *demos);
  const int iterations = 2;

  // by hand, as ParkingSession::BuildRun and LearnStyleMmp built it
  ParkingLotPlanner by_hand(lp, po);
  ASSERT_TRUE(by_hand.SetDemonstrations(*demos).ok());
  const StyleExperimentOptions style;
  auto direct = learners::MmpLearner::Create(
      {{&by_hand, mu, Eigen::VectorXd::Constant(1, style.mmp_loss), 1.0}},
      ParkingMmpOptions(style.mmp_rate, style.mmp_regularization, iterations, style.mmp_loss));
  ASSERT_TRUE(direct.ok()) << direct.error().message;

  // through the registry: the planner supplies the loss and the feasible rewards
  ParkingLotPlanner planner(lp, po);
  const learners::LearnerRegistry registry = ParkingLearners();
  const learners::LearnerInfo& info = *registry.Find("mmp");
  learners::LearningProblem problem;
  problem.planner = &planner;
  problem.mu_expert = mu;
  auto no_loss = learners::MakeLearner(info, {{"iterations", iterations}}, problem);
  ASSERT_FALSE(no_loss.ok());  // no demonstrations for the loss yet: the planner says so
  EXPECT_NE(no_loss.error().message.find("SetDemonstrations"), std::string::npos) << no_loss.error().message;
  ASSERT_TRUE(planner.SetDemonstrations(*demos).ok());
  auto via = learners::MakeLearner(info, {{"iterations", iterations}}, problem);
  ASSERT_TRUE(via.ok()) << via.error().message;

  for (int t = 0; t < iterations; ++t) {
    SCOPED_TRACE(t);
    auto a = (*direct)->Step({});
    auto b = (*via)->Step({});
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ((*a)->weights, (*b)->weights);
    EXPECT_EQ((*a)->mu, (*b)->mu);
    EXPECT_EQ((*a)->objective, (*b)->objective);
    EXPECT_EQ((*a)->Extra("hinge"), (*b)->Extra("hinge"));
    EXPECT_EQ((*a)->Extra("alpha"), (*b)->Extra("alpha"));
  }
  EXPECT_TRUE((*via)->Done());
  EXPECT_EQ((*direct)->Learned().weights, (*via)->Learned().weights);
  // the projection came along: feasible costs, the length weight below −ℓ − 10⁻³
  EXPECT_LE((*via)->Learned().weights.maxCoeff(), 0.0);
  EXPECT_LE((*via)->Learned().weights[kLength], -style.mmp_loss - 1e-3 + 1e-12);
}

TEST(ParkingRegistry, TheLossWeightIsChecked) {
  const LotPlanner lp(Load("training"));
  ParkingLotPlanner planner(lp, PlannerOptions{});
  EXPECT_FALSE(planner.MmpLoss(nullptr, -1.0).ok());
  auto demos = LoadDemonstrations(kAssets + "demos-reverse.json", lp.lot());
  ASSERT_TRUE(demos.ok());
  ASSERT_TRUE(planner.SetDemonstrations(*demos).ok());
  Result<learners::LossAugmentation> loss = planner.MmpLoss(nullptr, 0.3);
  ASSERT_TRUE(loss.ok());
  EXPECT_EQ(loss->loss, Eigen::VectorXd::Constant(1, 0.3));
  ASSERT_TRUE(static_cast<bool>(loss->projection));
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(kNumFeatures, 0.5);
  EXPECT_EQ(loss->projection(w), ParkingMmpOptions(1, 0, 1, 0.3).projection(w));
}

}  // namespace
}  // namespace apprentice::tasks::parking
