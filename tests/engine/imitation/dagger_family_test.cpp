// Behavioural cloning and DAgger on the compounding-error toy (engine/imitation/toy_chain.h;
// shared ALGORITHMS.md §8 and check 7): DAgger's data set holds learner-visited states labelled by
// the expert and BC's does not; the learned policies' Monte-Carlo costs against the exact
// formulas (BC 37.24 ± 3 %, DAgger 0.990 ± 5 %); the live frame's contract.

#include <gtest/gtest.h>

#include <cmath>

#include "engine/imitation/dagger_family.h"
#include "engine/imitation/scripted_person.h"
#include "engine/imitation/toy_chain.h"

namespace apprentice::imitation {
namespace {

ImitationProblem ChainProblem(double epsilon, int demo_episodes, uint64_t seed = 1) {
  ImitationProblem p;
  p.environment = std::make_unique<ChainEnvironment>(100, epsilon);
  p.expert = std::make_unique<ChainExpert>();
  p.demonstrations = ChainDemonstrations(100, demo_episodes);
  p.policy.kind = "tabular";
  p.policy.members = 1;
  p.seed = seed;
  return p;
}

std::unique_ptr<ImitationLearner> Make(Variant v, ImitationOptions o, ImitationProblem p) {
  Result<std::unique_ptr<ImitationLearner>> l = MakeImitationLearner(v, o, std::move(p));
  EXPECT_TRUE(l.ok()) << (l.ok() ? "" : l.error().message);
  return l.ok() ? std::move(*l) : nullptr;
}

void RunAll(ImitationLearner& l) {
  while (!l.Done()) {
    auto r = l.Step({});
    ASSERT_TRUE(r.ok()) << r.error().message;
  }
}

TEST(ChainToy, ExactFormulasGiveTheReferenceNumbers) {
  EXPECT_NEAR(ChainBcCost(100, 0.01), 37.24, 0.005);
  EXPECT_NEAR(ChainDaggerCost(100, 0.01), 0.9902, 0.00005);
  EXPECT_NEAR(ChainBcCost(100, 0.01) / (0.01 * 100 * 100 / 2), 0.745, 0.001);  // εT²/2 = 50 is the bound
}

TEST(Dagger, DataSetHoldsLearnerVisitedStatesLabelledByTheExpert) {
  ImitationOptions o;
  o.iterations = 3;
  o.episodes = 5;
  o.eval_episodes = 2;
  auto dagger = Make(Variant::kDagger, o, ChainProblem(0.05, 2));
  ASSERT_TRUE(dagger);
  RunAll(*dagger);
  const std::shared_ptr<const Dataset> d = dagger->LatestDataset();
  int robot_visited = 0, off_track_labelled_back = 0;
  for (const Sample& s : d->samples) {
    if (s.actor == Actor::kRobot) {
      ++robot_visited;
      // the label is the expert's action in that state, not what the robot did
      EXPECT_EQ(s.action.index, s.observation[0] > 0.5 ? ChainEnvironment::kBack : ChainEnvironment::kAhead);
    }
    if (s.observation[0] > 0.5 && s.action.index == ChainEnvironment::kBack) ++off_track_labelled_back;
  }
  EXPECT_GT(robot_visited, 500);  // iterations 2 and 3 (β = 0): every step is the robot's
  EXPECT_GT(off_track_labelled_back, 0);
  // β_1 = 1, then I(i = 1)
  EXPECT_EQ(dagger->History()[0]->Extra("beta"), 1.0);
  EXPECT_EQ(dagger->History()[1]->Extra("beta"), 0.0);

  auto bc = Make(Variant::kBc, o, ChainProblem(0.05, 2));
  ASSERT_TRUE(bc);
  RunAll(*bc);
  EXPECT_EQ(bc->History().size(), 1u);
  for (const Sample& s : bc->LatestDataset()->samples) {
    EXPECT_NE(s.actor, Actor::kRobot);
    EXPECT_EQ(s.observation[0], 0.0);  // the expert's states only: always on the track
  }
}

// ALGORITHMS.md check 7 with the actual learners' policies; 20,000 roll-outs each
TEST(ChainToy, LearnedPoliciesReproduceBcAndDaggerCosts) {
  ImitationOptions o;
  o.iterations = 3;
  o.episodes = 20;
  o.eval_episodes = 0;
  auto bc = Make(Variant::kBc, o, ChainProblem(0.01, 5));
  auto dagger = Make(Variant::kDagger, o, ChainProblem(0.01, 5));
  ASSERT_TRUE(bc && dagger);
  RunAll(*bc);
  RunAll(*dagger);
  const auto bc_policy = bc->LearnedPolicy();
  const auto dagger_policy = dagger->LearnedPolicy();
  ASSERT_TRUE(bc_policy && dagger_policy);
  const ChainEstimate bc_cost =
      ChainMonteCarlo([&](const Eigen::VectorXd& obs) { return bc_policy->Act(obs); }, 100, 0.01, 20000, 7);
  const ChainEstimate dagger_cost =
      ChainMonteCarlo([&](const Eigen::VectorXd& obs) { return dagger_policy->Act(obs); }, 100, 0.01, 20000, 7);
  EXPECT_NEAR(bc_cost.mean, 37.24, 0.03 * 37.24) << "± " << bc_cost.standard_error;
  EXPECT_NEAR(dagger_cost.mean, 0.990, 0.05 * 0.990) << "± " << dagger_cost.standard_error;
}

TEST(LiveFrame, PublishedEveryStepWithBoundedGaugesAndWhoIsInControl) {
  ImitationOptions o;
  o.iterations = 1;
  o.episodes = 12;
  o.eval_episodes = 0;
  auto dagger = Make(Variant::kDagger, o, ChainProblem(0.01, 1));
  ASSERT_TRUE(dagger);
  const auto before = dagger->Live();
  ASSERT_TRUE(before);
  RunAll(*dagger);
  const auto live = dagger->Live();
  EXPECT_NE(live, before);
  EXPECT_EQ(static_cast<int>(live->gauges.size()), 600);  // 1,200 steps, the last 600 kept
  EXPECT_EQ(live->gauges.back().episode, live->episode);
  EXPECT_LT(live->gauges.front().episode, live->gauges.back().episode);  // oldest first
  EXPECT_EQ(live->actor, Actor::kExpert);  // β_1 = 1
  EXPECT_FALSE(live->scene.Empty());
  EXPECT_EQ(live->dataset_size, dagger->LatestDataset()->size());
  EXPECT_EQ(live->supervised_steps, 1200);
}

TEST(HgDagger, OnlyInterventionSegmentsJoinTheDataSet) {
  PersonScript script;
  script.windows = {{10, 20}};  // takes over for steps 10..19 of every episode
  ScriptedPerson person(std::make_unique<ChainExpert>(), script);
  ImitationProblem p = ChainProblem(0.01, 1);
  p.person = &person;
  p.policy.members = 2;
  ImitationOptions o;
  o.iterations = 1;
  o.episodes = 3;
  o.eval_episodes = 0;
  auto hg = Make(Variant::kHgDagger, o, std::move(p));
  ASSERT_TRUE(hg);
  RunAll(*hg);
  const auto d = hg->LatestDataset();
  int person_samples = 0;
  for (const Sample& s : d->samples) {
    if (s.reason == Reason::kDemonstration) continue;
    ++person_samples;
    EXPECT_EQ(s.actor, Actor::kPerson);
    EXPECT_EQ(s.reason, Reason::kPersonTookOver);
    EXPECT_GE(s.step, 10);
    EXPECT_LT(s.step, 20);
  }
  EXPECT_EQ(person_samples, 30);
  EXPECT_EQ(hg->History()[0]->Extra("person"), 3);
  EXPECT_EQ(person.takeovers(), 3);
}

}  // namespace
}  // namespace apprentice::imitation
