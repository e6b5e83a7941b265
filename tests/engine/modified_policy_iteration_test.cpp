// Policy iteration / modified policy iteration against value iteration (the independent
// reference): the same values, the same greedy policy, ties included, the same certificate.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/solvers.h"
#include "tests/engine/test_mdps.h"

namespace apprentice::engine {
namespace {

using testing::FromDense;
using testing::RandomMdp;
using testing::RandomVector;

constexpr PolicyEvaluation kAll[] = {PolicyEvaluation::kSparseLU, PolicyEvaluation::kIterative,
                                     PolicyEvaluation::kSweeps};

ModifiedPolicyIterationOptions Tight(PolicyEvaluation e) {
  ModifiedPolicyIterationOptions o;
  // an iterative evaluation's round-off (relative 1e-14 of ‖R‖/(1−γ)) sits near 1e-12
  o.tolerance = e == PolicyEvaluation::kIterative ? 1e-11 : 1e-12;
  o.evaluation = e;
  return o;
}

ValueIterationResult ReferenceValueIteration(const TabularMdp& mdp, const Reward& r) {
  ValueIterationOptions o;
  o.tolerance = 1e-12;
  return SolveValueIteration(mdp, r, o);
}

void ExpectSameSolution(const ValueIterationResult& vi, const ModifiedPolicyIterationResult& pi) {
  ASSERT_TRUE(pi.converged);
  EXPECT_LT((pi.values - vi.values).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(pi.greedy.Actions(), vi.greedy.Actions());
  EXPECT_LE(pi.error_bound, 1e-9);
}

// State 0 (reward 0): actions 1 and 2 both move to state 1 (reward 1, absorbing), action 0 to
// state 2 (reward 0.5, absorbing); γ = 0.9. By hand: V(1) = 10, V(2) = 5, Q(0, ·) = (4.5, 9, 9),
// so V(0) = 9 and the exact tie between actions 1 and 2 goes to the lowest id, 1.
TEST(ModifiedPolicyIteration, MatchesHandDerivedValuesAndBreaksTheTieLow) {
  const TabularMdp mdp =
      FromDense({{{0, 0, 1}, {0, 1, 0}, {0, 1, 0}}, {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}}, {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}}},
                0.9);
  const Reward r{Eigen::Vector3d(0.0, 1.0, 0.5), {}};
  const ValueIterationResult vi = ReferenceValueIteration(mdp, r);
  for (PolicyEvaluation e : kAll) {
    SCOPED_TRACE(static_cast<int>(e));
    const ModifiedPolicyIterationResult pi = SolveModifiedPolicyIteration(mdp, r, Tight(e));
    ASSERT_TRUE(pi.converged);
    EXPECT_NEAR(pi.values[0], 9.0, 1e-9);
    EXPECT_NEAR(pi.values[1], 10.0, 1e-9);
    EXPECT_NEAR(pi.values[2], 5.0, 1e-9);
    EXPECT_EQ(pi.greedy.Actions(), (std::vector<ActionId>{1, 0, 0}));  // states 1, 2: all tie
    ExpectSameSolution(vi, pi);
  }
}

TEST(ModifiedPolicyIteration, MatchesValueIterationOnRandomMdps) {
  for (uint64_t seed : {1, 2, 3, 4}) {
    SCOPED_TRACE(seed);
    TabularMdp mdp = RandomMdp(80, 4, 3, 3, 0.95, seed);
    Reward r{mdp.state_features * RandomVector(3, seed + 10), {}};
    if (seed % 2 == 0) {  // terminal states and a state-action reward too
      mdp.terminal.assign(80, 0);
      mdp.terminal[5] = mdp.terminal[17] = 1;
      r.state_action = RandomVector(80 * 4, seed + 20, -0.1, 0.1);
    }
    const ValueIterationResult vi = ReferenceValueIteration(mdp, r);
    for (PolicyEvaluation e : kAll) {
      SCOPED_TRACE(static_cast<int>(e));
      ExpectSameSolution(vi, SolveModifiedPolicyIteration(mdp, r, Tight(e)));
    }
  }
}

// Two identical actions everywhere (A = 4: actions 2, 3 copy actions 0, 1): every state ties, and
// both solvers must pick the lower copy.
TEST(ModifiedPolicyIteration, ExactTiesOnARandomMdpGoToTheLowestAction) {
  const TabularMdp base = RandomMdp(40, 2, 3, 2, 0.9, 7);
  TransitionsBuilder b(40, 4);
  for (StateId s = 0; s < 40; ++s) {
    const auto succ = base.transitions.Successors(s);
    for (ActionId a = 0; a < 4; ++a)
      for (size_t j = 0; j < succ.size(); ++j) {
        const double p = base.transitions.Probability(s, a % 2, static_cast<int>(j));
        if (p > 0) b.Add(s, a, succ[j], p);
      }
  }
  TabularMdp mdp = base;
  mdp.transitions = std::move(b).Build().value();
  const Reward r{mdp.state_features * Eigen::Vector2d(1.0, -0.5), {}};
  const ValueIterationResult vi = ReferenceValueIteration(mdp, r);
  for (PolicyEvaluation e : kAll) {
    const ModifiedPolicyIterationResult pi = SolveModifiedPolicyIteration(mdp, r, Tight(e));
    ExpectSameSolution(vi, pi);
    for (ActionId a : pi.greedy.Actions()) EXPECT_LT(a, 2);
  }
}

// A loose tolerance: the certificate holds against V* (value iteration at 1e-13).
TEST(ModifiedPolicyIteration, ErrorBoundHoldsAtALooseTolerance) {
  const TabularMdp mdp = RandomMdp(60, 3, 4, 3, 0.99, 11);
  const Reward r{mdp.state_features * RandomVector(3, 12), {}};
  ValueIterationOptions tight;
  tight.tolerance = 1e-13;
  const Eigen::VectorXd v_star = SolveValueIteration(mdp, r, tight).values;
  for (PolicyEvaluation e : kAll) {
    ModifiedPolicyIterationOptions o;
    o.evaluation = e;
    o.tolerance = 1e-3;
    o.evaluation_sweeps = 5;
    const ModifiedPolicyIterationResult pi = SolveModifiedPolicyIteration(mdp, r, o);
    ASSERT_TRUE(pi.converged);
    EXPECT_LT(pi.residual, 1e-3);
    EXPECT_LE((pi.values - v_star).cwiseAbs().maxCoeff(), pi.error_bound + 1e-12);
  }
}

// Warm starts (a previous policy and values) change the work, not the answer.
TEST(ModifiedPolicyIteration, WarmStartGivesTheColdResult) {
  const TabularMdp mdp = RandomMdp(80, 4, 3, 3, 0.95, 21);
  const Reward r1{mdp.state_features * RandomVector(3, 22), {}};
  const Reward r2{mdp.state_features * (RandomVector(3, 22) + 0.05 * RandomVector(3, 23)), {}};
  for (PolicyEvaluation e : kAll) {
    SCOPED_TRACE(static_cast<int>(e));
    const ModifiedPolicyIterationResult first = SolveModifiedPolicyIteration(mdp, r1, Tight(e));
    const ModifiedPolicyIterationResult cold = SolveModifiedPolicyIteration(mdp, r2, Tight(e));
    ModifiedPolicyIterationOptions o = Tight(e);
    o.initial_policy = first.greedy.Actions();
    o.initial_values = first.values;
    const ModifiedPolicyIterationResult warm = SolveModifiedPolicyIteration(mdp, r2, o);
    EXPECT_EQ(warm.greedy.Actions(), cold.greedy.Actions());
    EXPECT_LT((warm.values - cold.values).cwiseAbs().maxCoeff(), 1e-10);
    // from the optimum itself: one evaluation certifies it
    o.initial_policy = cold.greedy.Actions();
    o.initial_values = cold.values;
    if (e == PolicyEvaluation::kSparseLU) EXPECT_EQ(SolveModifiedPolicyIteration(mdp, r2, o).improvements, 1);
  }
}

TEST(ModifiedPolicyIteration, NaNRewardEndsUnconverged) {
  const TabularMdp mdp = RandomMdp(10, 2, 2, 1, 0.9, 3);
  Reward r{Eigen::VectorXd::Zero(10), {}};
  r.state[4] = std::numeric_limits<double>::quiet_NaN();
  for (PolicyEvaluation e : kAll) EXPECT_FALSE(SolveModifiedPolicyIteration(mdp, r, Tight(e)).converged);
}

}  // namespace
}  // namespace apprentice::engine
