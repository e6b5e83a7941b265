#include "engine/learners/mmp.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/learners/tabular_planner.h"
#include "engine/rng.h"
#include "engine/solvers.h"
#include "engine/trajectory.h"
#include "engine/visitation.h"
#include "tasks/gridworld/gridworld.h"

namespace apprentice::learners {
namespace {

namespace gw = tasks::gridworld;

// A deterministic 6 × 6 map with three terrains, 2 × 2 macro-cell indicators and a terminal goal pad, starting at (0, 0); the
// demonstration is the optimal path under w_true.
struct Map {
  gw::GridWorld grid;
  engine::TabularMdp mdp;
  engine::Trajectory demo;
  Eigen::VectorXd mu;  // (1−γ) Σ γ^t φ(s_t) along the demo
};

const Eigen::VectorXd& TrueWeights() {
  static const Eigen::VectorXd w = [] {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(13);  // terrains, then 3 × 3 macro-cells of 2 × 2
    v.head(4) << -0.05, -0.3, -1.0, 2.0;
    return v;
  }();
  return w;
}

Map MakeMap(uint64_t seed) {
  Map m;
  m.grid.width = m.grid.height = 6;
  m.grid.gamma = 0.95;
  m.grid.terrains = {{"road"}, {"grass"}, {"rock"}, {"goal"}};
  m.grid.macro_cell = 2;  // 2 × 2 blocks tell paths apart that cross the same terrains
  engine::Rng rng(seed);
  m.grid.terrain.resize(36);
  for (auto& t : m.grid.terrain) t = static_cast<uint8_t>(rng.UniformInt(3));
  m.grid.goal = gw::Cell{5, 5};
  m.grid.terrain[35] = 3;
  m.grid.starts = {gw::Cell{0, 0}};
  m.mdp = gw::BuildMdp(m.grid).value();
  engine::ValueIterationOptions o;
  o.tolerance = 1e-12;
  const auto vi = engine::SolveValueIteration(m.mdp, engine::LinearReward(m.mdp, TrueWeights()), o);
  m.demo = engine::SampleTrajectories(m.mdp, vi.greedy, 1, 100, 1)[0];
  EXPECT_EQ(m.demo.states.back(), 35);  // it reaches the goal
  m.mu = engine::FeatureExpectations(m.mdp, vi.greedy).value() * (1.0 - m.mdp.gamma);
  return m;
}

// The lecture's structured margin, by hand: two demonstrations on a 3-state, 3-action MDP. State 0
// is seen with actions 0 and 2, state 1 with action 1, state 2 never (or only as a last state, with
// no action): l(s, a) = 1 exactly for (0, 1), (1, 0), (1, 2).
TEST(Mmp, DisagreementLossCountsObservedStatesWhereTheActionsDiffer) {
  engine::Trajectory a, b;
  a.states = {0, 1, 2};
  a.actions = {0, 1};
  b.states = {0, 0};
  b.actions = {2};
  const Eigen::VectorXd l = DisagreementLoss(3, 3, {a, b}, 2.0);
  Eigen::VectorXd expected(9);
  expected << 0, 2, 0,  2, 0, 2,  0, 0, 0;
  EXPECT_EQ(l, expected);
}

// The loss-augmented plan with a state-action loss: the reported loss is l·d(π) scaled by (1−γ),
// checked against the occupancy of the returned policy computed independently
TEST(Mmp, StateActionLossAugmentedPlanReportsItsLossUnderItsOccupancy) {
  const Map m = MakeMap(3);
  TabularPlanner planner(m.mdp);
  const Eigen::VectorXd l = DisagreementLoss(36, m.mdp.num_actions(), {m.demo}, 0.5);
  ASSERT_GT(l.sum(), 0.0);
  const Eigen::VectorXd w = Eigen::VectorXd::Zero(13);  // under w = 0 only the loss matters
  Result<BestResponse> br = planner.SolveLossAugmented(w, l, {});
  ASSERT_TRUE(br.ok()) << br.error().message;
  engine::VisitationOptions vo;
  const Eigen::VectorXd d = engine::DiscountedStateVisitation(m.mdp, *br->policy, vo).value();
  double expected = 0.0;
  for (int s = 0; s < 36; ++s)
    if (!m.mdp.IsTerminal(s))
      for (int a = 0; a < m.mdp.num_actions(); ++a)
        expected += d[s] * br->policy->Probability(s, a) * l[s * m.mdp.num_actions() + a];
  EXPECT_NEAR(br->loss, expected * (1.0 - m.mdp.gamma), 1e-9);
  EXPECT_GT(br->loss, 0.0);  // with nothing else to gain, the plan collects the margin
  // the expert's own actions carry no loss: the demonstration's loss is 0
  for (size_t t = 0; t < m.demo.actions.size(); ++t)
    EXPECT_EQ(l[m.demo.states[t] * m.mdp.num_actions() + m.demo.actions[t]], 0.0);
  EXPECT_FALSE(planner.SolveLossAugmented(w, Eigen::VectorXd::Zero(37), {}).ok());  // neither S nor S·A
}

// The two maps of the learning tests, each a world with its planner and its off-path loss.
struct TwoMaps {
  std::vector<Map> maps;
  std::vector<std::unique_ptr<TabularPlanner>> planners;
  std::vector<MmpWorld> worlds;
  TwoMaps() {
    for (uint64_t seed : {1, 2}) maps.push_back(MakeMap(seed));
    for (const Map& m : maps) {
      planners.push_back(std::make_unique<TabularPlanner>(m.mdp));
      worlds.push_back({planners.back().get(), m.mu, OffPathLoss(36, {m.demo}), 1.0});
    }
  }
};

TEST(Mmp, LearnedCostsMakeTheDemonstratedPathsOptimalOnceTheMarginIsMet) {
  const TwoMaps two;
  const std::vector<Map>& maps = two.maps;
  MmpOptions o;
  o.regularization = 1e-3;
  o.rate = 50.0;
  o.max_iterations = 500;
  auto learner = MmpLearner::Create(two.worlds, o).value();
  ASSERT_TRUE(RunToCompletion(*learner, {}).ok());
  const auto& h = learner->History();

  // hinges are never negative (the demonstration is a feasible flow with zero loss)
  for (const auto& r : h) EXPECT_GE(r->Extra("hinge"), -1e-9);
  // under the stated step rule the objective falls: best of the last 50 well below the start
  double late_best = INFINITY;
  for (size_t i = h.size() - 50; i < h.size(); ++i) late_best = std::min(late_best, h[i]->objective);
  EXPECT_LT(late_best, 0.1 * h.front()->objective);

  // the margin is met at some iteration, and there w makes each demonstrated path optimal: the
  // greedy policy rolls out exactly the demonstration
  int met = -1;
  for (size_t i = 0; i < h.size() && met < 0; ++i)
    if (h[i]->Extra("margins_met") == 1.0) met = static_cast<int>(i);
  ASSERT_GE(met, 0) << "hinge at the end " << h.back()->Extra("hinge");
  for (const Map& m : maps) {
    engine::ValueIterationOptions vo;
    vo.tolerance = 1e-12;
    const auto vi = engine::SolveValueIteration(m.mdp, engine::LinearReward(m.mdp, h[met]->weights), vo);
    const auto path = engine::SampleTrajectories(m.mdp, vi.greedy, 1, 100, 1)[0];
    EXPECT_EQ(path.states, m.demo.states);
  }
  const LearnedResult learned = learner->Learned();
  // the learner keeps the best w (the subgradient method is not monotone)
  size_t best = 0;
  for (size_t i = 0; i < h.size(); ++i)
    if (h[i]->objective < h[best]->objective) best = i;
  EXPECT_EQ(learned.weights, h[best]->weights);
  ASSERT_EQ(learned.policies.size(), 1u);
}

// Per-feature (AdaGrad) steps, by hand: w_1 = w_0 − r·g_0/|g_0| per feature (each moves by exactly r
// against its subgradient's sign, whatever its scale), w_2 = w_1 − r·g_1/√(g_0² + g_1²); g_t = λw_t +
// μ(π*_t) − μ_E with one world of β = 1 and no projection.
TEST(Mmp, PerFeatureStepsFollowAdaGradsRule) {
  const Map m = MakeMap(1);
  TabularPlanner planner(m.mdp);
  MmpOptions o;
  o.regularization = 1e-3;
  o.rate = 0.3;
  o.max_iterations = 3;
  o.per_feature_steps = true;
  auto learner = MmpLearner::Create({{&planner, m.mu, OffPathLoss(36, {m.demo}), 1.0}}, o).value();
  ASSERT_TRUE(RunToCompletion(*learner, {}).ok());
  const auto& h = learner->History();
  ASSERT_EQ(h.size(), 3u);
  const Eigen::VectorXd g0 = o.regularization * h[0]->weights + h[0]->mu - m.mu;
  const Eigen::VectorXd g1 = o.regularization * h[1]->weights + h[1]->mu - m.mu;
  for (int j = 0; j < g0.size(); ++j) {
    SCOPED_TRACE(j);
    const double step0 = std::abs(g0[j]) > 1e-9 ? o.rate * g0[j] / std::abs(g0[j]) : 0.0;
    EXPECT_NEAR(h[1]->weights[j], h[0]->weights[j] - step0, 1e-9);
    const double norm = std::sqrt(g0[j] * g0[j] + g1[j] * g1[j] + 1e-12);
    EXPECT_NEAR(h[2]->weights[j], h[1]->weights[j] - o.rate * g1[j] / norm, 1e-9);
  }
  // the plain rule moves each feature by α·g instead: not by the same amount
  o.per_feature_steps = false;
  auto plain = MmpLearner::Create({{&planner, m.mu, OffPathLoss(36, {m.demo}), 1.0}}, o).value();
  ASSERT_TRUE(RunToCompletion(*plain, {}).ok());
  EXPECT_NEAR((plain->History()[1]->weights - h[0]->weights - (-o.rate * g0)).norm(), 0.0, 1e-9);
}

// and they learn: the two maps' margins are met, with per-feature steps of rate 1 (each feature's
// first step is 1, the size of the true weights)
TEST(Mmp, PerFeatureStepsMeetTheMargins) {
  const TwoMaps two;
  MmpOptions o;
  o.regularization = 1e-3;
  o.rate = 1.0;
  o.max_iterations = 500;
  o.per_feature_steps = true;
  auto learner = MmpLearner::Create(two.worlds, o).value();
  ASSERT_TRUE(RunToCompletion(*learner, {}).ok());
  const auto& h = learner->History();
  bool met = false;
  for (const auto& r : h) met = met || r->Extra("margins_met") == 1.0;
  EXPECT_TRUE(met) << "hinge at the end " << h.back()->Extra("hinge");
  EXPECT_LT(learner->History().back()->objective, 0.1 * h.front()->objective);
}

TEST(Mmp, RejectsBadInput) {
  const Map m = MakeMap(3);
  TabularPlanner planner(m.mdp);
  MmpOptions o;
  EXPECT_FALSE(MmpLearner::Create({}, o).ok());
  Eigen::VectorXd neg = OffPathLoss(36, {m.demo});
  neg[0] = -1.0;
  EXPECT_FALSE(MmpLearner::Create({{&planner, m.mu, neg, 1.0}}, o).ok());
  EXPECT_FALSE(MmpLearner::Create({{&planner, Eigen::VectorXd::Zero(13), OffPathLoss(36, {m.demo}), 1.0}}, o).ok());
  MmpOptions bad = o;
  bad.rate = 0.0;
  EXPECT_FALSE(MmpLearner::Create({{&planner, m.mu, OffPathLoss(36, {m.demo}), 1.0}}, bad).ok());
  bad = o;
  bad.max_iterations = 0;
  EXPECT_FALSE(MmpLearner::Create({{&planner, m.mu, OffPathLoss(36, {m.demo}), 1.0}}, bad).ok());
}

}  // namespace
}  // namespace apprentice::learners
