// Learned-behaviour metrics (engine/learners/metrics.h) on a 3-state chain with hand-derived values.
//
// The chain: states 0, 1, 2; action 0 = left, 1 = right (deterministic; the ends stay put); one-hot
// features; start in state 0; γ = 1/2; true weights w* = (0, 0, 1) (only state 2 pays).
//   Q*: V*(2) = 1/(1−γ) = 2, V*(1) = γ·2 = 1, V*(0) = γ·1 = 1/2; right is the unique optimum
//       everywhere (s0: 1/2 vs 1/4, s1: 1 vs 1/4, s2: 2 vs 3/2).
//   always right: visits 0, 1, 2, 2, …  μ = (1, 1/2, 1/2), value 1/2; d_E normalised (1/2, 1/4, 1/4).
//   always left:  stays in 0            μ = (2, 0, 0),   value 0.
//   right, right, left: 0, 1, 2, 1, 2, … μ = (1, 2/3, 1/3), value 1/3; wrong only in state 2 (1/4).
//   uniform: d = (22/15, 2/5, 2/15) from d0 = 1 + (d0 + d1)/4, d1 = (d0 + d2)/4, d2 = (d1 + d2)/4;
//       value 2/15; half its mass on the optimal action everywhere.

#include "engine/learners/metrics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "engine/rng.h"
#include "engine/solvers.h"
#include "engine/visitation.h"

#include "tests/engine/test_mdps.h"

namespace apprentice::learners {
namespace {

engine::TabularMdp Chain() {
  // P[s][a][s']
  engine::TabularMdp mdp = engine::testing::FromDense(
      {{{1, 0, 0}, {0, 1, 0}}, {{1, 0, 0}, {0, 0, 1}}, {{0, 1, 0}, {0, 0, 1}}}, 0.5);
  mdp.initial = Eigen::Vector3d(1, 0, 0);
  return mdp;
}

std::shared_ptr<const engine::Policy> Actions(std::vector<engine::ActionId> a) {
  return std::make_shared<const engine::Policy>(engine::Policy::Deterministic(std::move(a), 2));
}

LearnedResult Mixture(std::vector<std::shared_ptr<const engine::Policy>> policies, Eigen::VectorXd lambda) {
  LearnedResult r;
  r.policies = std::move(policies);
  r.lambda = std::move(lambda);
  return r;
}

LearnedResult Single(std::shared_ptr<const engine::Policy> p) { return Mixture({std::move(p)}, Eigen::VectorXd::Ones(1)); }

const Eigen::Vector3d kTrue(0, 0, 1);
const Eigen::Vector3d kMuOptimal(1, 0.5, 0.5);  // unscaled

TEST(Metrics, TheOptimalPolicyHasNoValueDifferenceAndFullAgreement) {
  const auto mdp = Chain();
  auto m = ComputeMetrics(mdp, kMuOptimal, Single(Actions({1, 1, 1})), kTrue, /*scaled=*/false);
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_NEAR(m->mu_distance_l2, 0.0, 1e-12);
  EXPECT_NEAR(m->mu_distance_linf, 0.0, 1e-12);
  EXPECT_TRUE(m->has_truth);
  EXPECT_NEAR(m->value_expert, 0.5, 1e-12);
  EXPECT_NEAR(m->value_learned, 0.5, 1e-12);
  EXPECT_NEAR(m->value_difference, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(m->policy_agreement, 1.0);
}

TEST(Metrics, BadPoliciesHaveTheirHandComputedValues) {
  const auto mdp = Chain();
  // always left: μ = (2, 0, 0); ‖(−1, 1/2, 1/2)‖₂ = √1.5, ∞-norm 1
  auto left = ComputeMetrics(mdp, kMuOptimal, Single(Actions({0, 0, 0})), kTrue, false);
  ASSERT_TRUE(left.ok()) << left.error().message;
  EXPECT_NEAR(left->mu_distance_l2, std::sqrt(1.5), 1e-12);
  EXPECT_NEAR(left->mu_distance_linf, 1.0, 1e-12);
  EXPECT_NEAR(left->value_learned, 0.0, 1e-12);
  EXPECT_NEAR(left->value_difference, 0.5, 1e-12);
  EXPECT_NEAR(left->policy_agreement, 0.0, 1e-12);
  // wrong only in state 2: value 1/3, agreement 1 − d_E(2) = 3/4
  auto last = ComputeMetrics(mdp, kMuOptimal, Single(Actions({1, 1, 0})), kTrue, false);
  ASSERT_TRUE(last.ok());
  EXPECT_NEAR(last->value_learned, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(last->value_difference, 1.0 / 6.0, 1e-12);
  EXPECT_NEAR(last->mu_distance_linf, 1.0 / 6.0, 1e-12);  // |1/2 − 1/3| = |1/2 − 2/3|
  EXPECT_NEAR(last->policy_agreement, 0.75, 1e-12);
  // uniform: value 2/15, agreement 1/2
  auto uniform = ComputeMetrics(
      mdp, kMuOptimal, Single(std::make_shared<const engine::Policy>(engine::Policy::Uniform(3, 2))), kTrue, false);
  ASSERT_TRUE(uniform.ok());
  EXPECT_NEAR(uniform->value_learned, 2.0 / 15.0, 1e-12);
  EXPECT_NEAR(uniform->value_difference, 0.5 - 2.0 / 15.0, 1e-12);
  EXPECT_NEAR(uniform->mu_distance_linf, 22.0 / 15.0 - 1.0, 1e-12);
  EXPECT_NEAR(uniform->policy_agreement, 0.5, 1e-12);
}

TEST(Metrics, AMixtureIsDrawnOnceAtTheStart) {
  const auto mdp = Chain();
  // ½ always right + ½ always left: μ_mix = (3/2, 1/4, 1/4), value 1/4, agreement 1/2;
  // scaled by (1 − γ) = 1/2: distances and values halve, agreement does not change
  const LearnedResult mix = Mixture({Actions({1, 1, 1}), Actions({0, 0, 0})}, Eigen::Vector2d(0.5, 0.5));
  auto m = ComputeMetrics(mdp, 0.5 * kMuOptimal, mix, kTrue, /*scaled=*/true);
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_NEAR(m->mu_distance_l2, 0.5 * std::sqrt(0.375), 1e-12);
  EXPECT_NEAR(m->mu_distance_linf, 0.25, 1e-12);
  EXPECT_NEAR(m->value_expert, 0.25, 1e-12);
  EXPECT_NEAR(m->value_learned, 0.125, 1e-12);
  EXPECT_NEAR(m->value_difference, 0.125, 1e-12);
  EXPECT_NEAR(m->policy_agreement, 0.5, 1e-12);
}

TEST(Metrics, TiesCountAsOptimalAndUnknownWeightsGiveDistancesOnly) {
  const auto mdp = Chain();
  // w* = 0: every action is optimal (exact ties), so any policy agrees fully and loses nothing
  auto tie = ComputeMetrics(mdp, kMuOptimal, Single(Actions({0, 1, 0})), Eigen::Vector3d::Zero(), false);
  ASSERT_TRUE(tie.ok());
  EXPECT_DOUBLE_EQ(tie->policy_agreement, 1.0);
  EXPECT_NEAR(tie->value_difference, 0.0, 1e-15);
  // no true weights: only the distances
  auto none = ComputeMetrics(mdp, kMuOptimal, Single(Actions({0, 0, 0})), Eigen::VectorXd(), false);
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->has_truth);
  EXPECT_NEAR(none->mu_distance_linf, 1.0, 1e-12);
  EXPECT_EQ(none->value_difference, 0.0);
  EXPECT_EQ(none->policy_agreement, 0.0);
}

// Above 20,000 states ComputeMetrics solves the occupancy by BiCGSTAB (the highway's 29,376 states
// fill in under a sparse LU); on a 25,000-state chain, where the LU is cheap, its μ and values
// agree with the LU's (engine::FeatureExpectations) to 1e-9 relative.
TEST(Metrics, LargeMdpsMatchTheSparseLuReference) {
  constexpr int S = 25'000;
  engine::TransitionsBuilder b(S, 2);
  engine::Rng rng(7);
  for (int s = 0; s < S; ++s) {
    const int left = std::max(s - 1, 0), right = std::min(s + 1, S - 1);
    const double stay = 0.1 + 0.3 * rng.Uniform();
    b.Add(s, 0, left, 1.0 - stay), b.Add(s, 0, s, stay);
    b.Add(s, 1, right, 0.8 - stay / 2), b.Add(s, 1, left, 0.2 - stay / 2), b.Add(s, 1, s, stay);
  }
  engine::TabularMdp mdp;
  mdp.transitions = std::move(b).Build().value();
  mdp.state_features.resize(S, 3);
  for (int s = 0; s < S; ++s) mdp.state_features.insert(s, s % 3) = 1.0;
  mdp.state_features.makeCompressed();
  mdp.initial = Eigen::VectorXd::Zero(S);
  mdp.initial.head(10).setConstant(0.1);
  mdp.gamma = 0.95;
  std::vector<engine::ActionId> actions(S);
  for (int s = 0; s < S; ++s) actions[s] = (s / 7) % 2;
  const auto policy = Actions(actions);
  const Eigen::Vector3d w(0.2, -0.5, 1.0);
  auto m = ComputeMetrics(mdp, Eigen::Vector3d(1, 1, 1), Single(policy), w, /*scaled=*/false);
  ASSERT_TRUE(m.ok()) << m.error().message;
  const Eigen::VectorXd mu_lu = engine::FeatureExpectations(mdp, *policy).value();
  EXPECT_LT((m->mu_mix - mu_lu).norm(), 1e-9 * mu_lu.norm());
  EXPECT_NEAR(m->value_learned, w.dot(mu_lu), 1e-9 * mu_lu.norm());
  ASSERT_EQ(m->mu_optimal.size(), 3);
  engine::ValueIterationOptions vo;
  vo.tolerance = 1e-10;
  const engine::ValueIterationResult opt = engine::SolveValueIteration(mdp, engine::LinearReward(mdp, w), vo);
  const Eigen::VectorXd mu_opt_lu = engine::FeatureExpectations(mdp, opt.greedy).value();
  EXPECT_LT((m->mu_optimal - mu_opt_lu).norm(), 1e-9 * mu_opt_lu.norm());
  EXPECT_GT(m->value_difference, 0.0);
}

TEST(Metrics, BadInputsAreClearErrors) {
  const auto mdp = Chain();
  auto empty = ComputeMetrics(mdp, kMuOptimal, LearnedResult{}, kTrue, false);
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.error().message.find("no policy"), std::string::npos) << empty.error().message;
  // a policy over 4 states in a 3-state MDP
  auto wrong_states = ComputeMetrics(mdp, kMuOptimal, Single(Actions({1, 1, 1, 1})), kTrue, false);
  ASSERT_FALSE(wrong_states.ok());
  EXPECT_NE(wrong_states.error().message.find("4 states"), std::string::npos) << wrong_states.error().message;
  // μ_E and w* of the wrong size
  auto wrong_mu = ComputeMetrics(mdp, Eigen::Vector2d(1, 0), Single(Actions({1, 1, 1})), kTrue, false);
  ASSERT_FALSE(wrong_mu.ok());
  EXPECT_NE(wrong_mu.error().message.find("mu_E has 2 features, the MDP 3"), std::string::npos);
  auto wrong_w = ComputeMetrics(mdp, kMuOptimal, Single(Actions({1, 1, 1})), Eigen::Vector2d(1, 0), false);
  ASSERT_FALSE(wrong_w.ok());
  EXPECT_NE(wrong_w.error().message.find("true weights have 2"), std::string::npos);
  // λ not matching the policies, or off the simplex
  auto wrong_lambda = ComputeMetrics(mdp, kMuOptimal, Mixture({Actions({1, 1, 1})}, Eigen::Vector2d(0.5, 0.5)), kTrue, false);
  ASSERT_FALSE(wrong_lambda.ok());
  EXPECT_NE(wrong_lambda.error().message.find("2 mixture weights for 1 policies"), std::string::npos);
  auto off_simplex =
      ComputeMetrics(mdp, kMuOptimal, Mixture({Actions({1, 1, 1}), Actions({0, 0, 0})}, Eigen::Vector2d(0.7, 0.7)), kTrue, false);
  ASSERT_FALSE(off_simplex.ok());
  EXPECT_NE(off_simplex.error().message.find("simplex"), std::string::npos);
}

}  // namespace
}  // namespace apprentice::learners
