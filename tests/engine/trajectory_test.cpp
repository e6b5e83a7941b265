#include "engine/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/hash.h"
#include "engine/visitation.h"
#include "tests/engine/test_mdps.h"

namespace apprentice::engine {
namespace {

using testing::FromDense;
using testing::RandomMdp;

// first computed on g++ 12 / x86-64; see AreDeterministicForASeed
constexpr uint64_t kExpectedRolloutHash = 5408606151162797803ULL;

TEST(HorizonForTail, IsTheDocumentedValue) {
  EXPECT_EQ(HorizonForTail(0.99, 0.01), 917);
  // definition: γ^H/(1−γ) ≤ tail < γ^(H−1)/(1−γ)
  for (double g : {0.5, 0.9, 0.95, 0.999}) {
    const int h = HorizonForTail(g, 0.01);
    EXPECT_LE(std::pow(g, h) / (1 - g), 0.01 * (1 + 1e-12));
    EXPECT_GT(std::pow(g, h - 1) / (1 - g), 0.01);
  }
}

TEST(EmpiricalFeatureExpectations, MatchesAHandComputation) {
  const TabularMdp mdp = FromDense({{{0.5, 0.5}}, {{0.5, 0.5}}}, 0.5);
  // demo 1: 0, 1, 1 → (1, 0.5 + 0.25); demo 2: 1 → (0, 1); mean (0.5, 0.875)
  std::vector<Trajectory> demos{{{0, 1, 1}, {}}, {{1}, {}}};
  EmpiricalOptions o;
  o.gamma = 0.5;
  const auto est = EmpiricalFeatureExpectations(mdp, demos, o);
  ASSERT_TRUE(est.ok()) << est.error().message;
  EXPECT_DOUBLE_EQ(est->mu[0], 0.5);
  EXPECT_DOUBLE_EQ(est->mu[1], 0.875);
  EXPECT_EQ(est->count, 2);
  EXPECT_EQ(est->min_length, 1);
  EXPECT_EQ(est->max_length, 3);
  o.scale = true;
  const auto scaled = EmpiricalFeatureExpectations(mdp, demos, o);
  EXPECT_DOUBLE_EQ(scaled->mu[1], 0.4375);
  EXPECT_TRUE(scaled->scaled);
}

TEST(EmpiricalFeatureExpectations, FlagsTruncatedDemosButNotOnesEndingAtATerminal) {
  TabularMdp mdp = FromDense({{{0, 1}}, {{0, 1}}}, 0.9);
  mdp.terminal = {0, 1};
  std::vector<Trajectory> demos{{{0, 1}, {0}}, {{0}, {}}};
  EmpiricalOptions o;
  o.gamma = 0.9;
  const auto est = EmpiricalFeatureExpectations(mdp, demos, o);
  ASSERT_TRUE(est.ok());
  EXPECT_EQ(est->truncated, 1);  // the second stops at state 0, which is not terminal
  EXPECT_NEAR(est->max_missing_tail, 0.9 / 0.1, 1e-12);
}

TEST(EmpiricalFeatureExpectations, RejectsBadInput) {
  const TabularMdp mdp = RandomMdp(4, 2, 2, 2, 0.9, 1);
  EmpiricalOptions o;
  EXPECT_FALSE(EmpiricalFeatureExpectations(mdp, {}, o).ok());
  EXPECT_FALSE(EmpiricalFeatureExpectations(mdp, {Trajectory{}}, o).ok());
  const auto off = EmpiricalFeatureExpectations(mdp, {Trajectory{{0, 9}, {}}}, o);
  ASSERT_FALSE(off.ok());
  EXPECT_NE(off.error().message.find("step 1"), std::string::npos) << off.error().message;
  EXPECT_FALSE(EmpiricalFeatureExpectations(mdp, {Trajectory{{0, 1}, {0, 7}}}, o).ok());
}

TEST(SampleTrajectories, AreDeterministicForASeed) {
  const TabularMdp mdp = RandomMdp(30, 3, 3, 2, 0.9, 2);
  const Policy pi = Policy::Uniform(30, 3);
  const auto a = SampleTrajectories(mdp, pi, 5, 40, 99);
  const auto b = SampleTrajectories(mdp, pi, 5, 40, 99);
  const auto c = SampleTrajectories(mdp, pi, 5, 40, 100);
  engine::Fnv1a ha, hc;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].states, b[i].states);
    EXPECT_EQ(a[i].actions, b[i].actions);
    for (StateId s : a[i].states) ha.AddWord(static_cast<uint64_t>(s));
    for (StateId s : c[i].states) hc.AddWord(static_cast<uint64_t>(s));
  }
  EXPECT_NE(ha.Value(), hc.Value());
  // determinism hash: the same streams on every build and platform (xoshiro256**, no std
  // distributions); a change here means saved seeds no longer reproduce old runs
  EXPECT_EQ(ha.Value(), kExpectedRolloutHash);
}

TEST(SampleTrajectory, StopsAtATerminalState) {
  TabularMdp mdp = FromDense({{{0, 1}}, {{0, 1}}}, 0.9);
  mdp.terminal = {0, 1};
  Rng rng(1);
  const Trajectory tr = SampleTrajectory(mdp, Policy::Uniform(2, 1), 10, rng, 0);
  EXPECT_EQ(tr.states, (std::vector<StateId>{0, 1}));
  EXPECT_EQ(tr.actions.size(), 1u);
}

TEST(MixturePolicy, DrawsOneComponentPerEpisode) {
  // two policies on a 2-state chain: π0 always action 0 (stay), π1 action 1 (switch)
  const TabularMdp mdp = FromDense({{{1, 0}, {0, 1}}, {{0, 1}, {1, 0}}}, 0.9);
  MixturePolicy mix{{Policy::Deterministic({0, 0}, 2), Policy::Deterministic({1, 1}, 2)},
                    Eigen::Vector2d(0.25, 0.75)};
  Rng rng(5);
  int alternating = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Trajectory tr = SampleTrajectory(mdp, mix, 6, rng, 0);
    const bool alt = tr.states == std::vector<StateId>{0, 1, 0, 1, 0, 1};
    const bool stay = tr.states == std::vector<StateId>{0, 0, 0, 0, 0, 0};
    ASSERT_TRUE(alt || stay) << "a mixture must not switch components within an episode";
    alternating += alt;
  }
  EXPECT_NEAR(alternating / double(n), 0.75, 0.015);
}

}  // namespace
}  // namespace apprentice::engine
