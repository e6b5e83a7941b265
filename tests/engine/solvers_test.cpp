#include "engine/solvers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "engine/numeric.h"
#include "tests/engine/test_mdps.h"

namespace apprentice::engine {
namespace {

using testing::FromDense;
using testing::RandomMdp;
using testing::RandomVector;

// State 0 (reward 0): action 0 stays, action 1 moves to state 1 (reward 1), which keeps the agent.
// By hand with γ = 0.9: V*(1) = 1/(1−γ) = 10, V*(0) = γ·10 = 9, π*(0) = 1.
TabularMdp TwoStates() {
  return FromDense({{{1, 0}, {0, 1}}, {{0, 1}, {0, 1}}}, 0.9);
}

TEST(ValueIteration, MatchesHandDerivedValues) {
  const TabularMdp mdp = TwoStates();
  Reward r{Eigen::Vector2d(0.0, 1.0), {}};
  for (SweepOrder order : {SweepOrder::kJacobi, SweepOrder::kGaussSeidel}) {
    ValueIterationOptions o;
    o.order = order;
    o.tolerance = 1e-12;
    const ValueIterationResult vi = SolveValueIteration(mdp, r, o);
    ASSERT_TRUE(vi.converged);
    EXPECT_NEAR(vi.values[0], 9.0, 1e-9);
    EXPECT_NEAR(vi.values[1], 10.0, 1e-9);
    EXPECT_EQ(vi.greedy.Action(0), 1);
    EXPECT_LE(std::abs(vi.values[1] - 10.0), vi.error_bound + 1e-10);  // + rounding
  }
}

TEST(ValueIteration, StoppingRuleBoundsTheError) {
  const TabularMdp mdp = RandomMdp(40, 3, 3, 4, 0.95, 7);
  const Reward r = LinearReward(mdp, RandomVector(4, 8));
  ValueIterationOptions exact;
  exact.tolerance = 1e-13;
  const Eigen::VectorXd v_star = SolveValueIteration(mdp, r, exact).values;
  for (SweepOrder order : {SweepOrder::kJacobi, SweepOrder::kGaussSeidel}) {
    ValueIterationOptions o;
    o.order = order;
    o.tolerance = 1e-4;
    const ValueIterationResult vi = SolveValueIteration(mdp, r, o);
    ASSERT_TRUE(vi.converged);
    EXPECT_LT(vi.residual, 1e-4);
    EXPECT_LE((vi.values - v_star).cwiseAbs().maxCoeff(), vi.error_bound + 1e-12);
  }
}

TEST(ValueIteration, AgreesWithExactPolicyEvaluationOfItsGreedyPolicy) {
  const TabularMdp mdp = RandomMdp(60, 4, 3, 5, 0.9, 11);
  const Reward r = LinearReward(mdp, RandomVector(5, 12));
  ValueIterationOptions o;
  o.tolerance = 1e-12;
  const ValueIterationResult vi = SolveValueIteration(mdp, r, o);
  const Result<Eigen::VectorXd> v_pi = EvaluatePolicy(mdp, r, vi.greedy);
  ASSERT_TRUE(v_pi.ok());
  EXPECT_LT((*v_pi - vi.values).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(BellmanResidual(mdp, r, *v_pi), 1e-9);
}

TEST(ValueIteration, GaussSeidelAndJacobiReachTheSameFixedPoint) {
  const TabularMdp mdp = RandomMdp(80, 3, 4, 3, 0.97, 21);
  const Reward r = LinearReward(mdp, RandomVector(3, 22));
  ValueIterationOptions j, g;
  j.order = SweepOrder::kJacobi;
  g.order = SweepOrder::kGaussSeidel;
  j.tolerance = g.tolerance = 1e-11;
  const auto a = SolveValueIteration(mdp, r, j);
  const auto b = SolveValueIteration(mdp, r, g);
  EXPECT_LT((a.values - b.values).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_EQ(a.greedy.Actions(), b.greedy.Actions());
}

TEST(ValueIteration, WarmStartFromTheSolutionStopsAtOnce) {
  const TabularMdp mdp = RandomMdp(30, 2, 2, 2, 0.9, 3);
  const Reward r = LinearReward(mdp, RandomVector(2, 4));
  ValueIterationOptions o;
  o.tolerance = 1e-10;
  const auto cold = SolveValueIteration(mdp, r, o);
  o.initial_values = cold.values;
  const auto warm = SolveValueIteration(mdp, r, o);
  EXPECT_EQ(warm.sweeps, 1);
  EXPECT_GT(cold.sweeps, 50);
}

TEST(ValueIteration, TerminalStatesKeepTheirReward) {
  TabularMdp mdp = TwoStates();
  mdp.terminal = {0, 1};
  Reward r{Eigen::Vector2d(0.0, 5.0), {}};
  const auto vi = SolveValueIteration(mdp, r);
  EXPECT_DOUBLE_EQ(vi.values[1], 5.0);
  EXPECT_NEAR(vi.values[0], 0.9 * 5.0, 1e-6);
}

TEST(ValueIteration, ExactTiesPickTheLowestAction) {
  // one state, three actions with the same outcome
  const TabularMdp mdp = FromDense({{{1}, {1}, {1}}}, 0.9);
  const auto vi = SolveValueIteration(mdp, Reward{Eigen::VectorXd::Ones(1), {}});
  EXPECT_EQ(vi.greedy.Action(0), 0);
}

// Policy iteration reaches V* (value iteration at 1e-12 is the reference) and certifies it: no
// action beats the returned one by more than the band, the Bellman residual is round-off.
TEST(PolicyIteration, ReachesTheOptimumAndCertifiesIt) {
  for (uint64_t seed : {1, 2, 3}) {
    const TabularMdp mdp = RandomMdp(60, 4, 3, 3, 0.95, seed);
    const Reward r{mdp.state_features * RandomVector(3, seed + 10), {}};
    ValueIterationOptions vo;
    vo.tolerance = 1e-12;
    const ValueIterationResult vi = SolveValueIteration(mdp, r, vo);
    const PolicyIterationResult pi = SolvePolicyIteration(mdp, r).value();
    EXPECT_LT((pi.values - vi.values).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT(pi.residual, 1e-10);
    for (StateId s = 0; s < mdp.num_states(); ++s)
      EXPECT_LE(pi.q.row(s).maxCoeff() - pi.q(s, pi.greedy.Action(s)), pi.band);
  }
}

// State 0 chooses between state 1 (reward 1) and state 2 (reward 1 + δ), both absorbing; γ = 0.9,
// so Q(0, 1) − Q(0, 0) = γδ/(1−γ) = 9δ by hand. A real preference of 9e-6 is kept where value
// iteration at a 1e-6 residual (ties within twice its error bound, ≈ 1.8e-5) calls it a tie; a
// difference of 9e-13 (round-off territory) is a tie, broken to the lowest action.
TEST(PolicyIteration, BreaksTiesOnlyWithinItsBand) {
  const TabularMdp mdp = FromDense({{{0, 1, 0}, {0, 0, 1}}, {{0, 1, 0}, {0, 1, 0}}, {{0, 0, 1}, {0, 0, 1}}}, 0.9);
  for (double delta : {1e-6, 1e-13}) {
    SCOPED_TRACE(delta);
    const Reward r{Eigen::Vector3d(0.0, 1.0, 1.0 + delta), {}};
    const PolicyIterationResult pi = SolvePolicyIteration(mdp, r).value();
    EXPECT_EQ(pi.greedy.Action(0), delta > 1e-9 ? 1 : 0);
    EXPECT_NEAR(pi.q(0, 1) - pi.q(0, 0), 9.0 * delta, 1e-12);
  }
  ValueIterationOptions loose;
  loose.tolerance = 1e-6;
  EXPECT_EQ(SolveValueIteration(mdp, Reward{Eigen::Vector3d(0.0, 1.0, 1.0 + 1e-6), {}}, loose).greedy.Action(0), 0);
}

TEST(ValueIteration, CancelledBeforeTheFirstSweep) {
  const TabularMdp mdp = RandomMdp(10, 2, 2, 2, 0.9, 5);
  std::stop_source source;
  source.request_stop();
  ValueIterationOptions o;
  o.stop = source.get_token();
  const auto vi = SolveValueIteration(mdp, LinearReward(mdp, Eigen::Vector2d(1, 0)), o);
  EXPECT_TRUE(vi.cancelled);
  EXPECT_FALSE(vi.converged);
  EXPECT_EQ(vi.sweeps, 0);
}

TEST(ValueIteration, NaNRewardEndsUnconvergedInsteadOfHanging) {
  const TabularMdp mdp = RandomMdp(10, 2, 2, 2, 0.9, 5);
  Reward r{Eigen::VectorXd::Zero(10), {}};
  r.state[3] = std::nan("");
  const auto vi = SolveValueIteration(mdp, r);
  EXPECT_FALSE(vi.converged);
  EXPECT_EQ(vi.sweeps, 1);
}

TEST(ValueIteration, StateActionRewardsEnterTheBackup) {
  // one state, two self-loop actions rewarded 1 and 3: V = 3/(1−γ)
  TabularMdp mdp = FromDense({{{1}, {1}}}, 0.5);
  Reward r{Eigen::VectorXd::Zero(1), Eigen::Vector2d(1.0, 3.0)};
  ValueIterationOptions o;
  o.tolerance = 1e-12;
  const auto vi = SolveValueIteration(mdp, r, o);
  EXPECT_NEAR(vi.values[0], 6.0, 1e-10);
  EXPECT_EQ(vi.greedy.Action(0), 1);
}

TEST(SoftValueIteration, MatchesTheClosedFormOfOneState) {
  // V = log Σ_a exp(r_a + γV)  ⇒  V = log Σ_a exp(r_a) / (1 − γ)
  TabularMdp mdp = FromDense({{{1}, {1}, {1}}}, 0.8);
  Reward r{Eigen::VectorXd::Zero(1), Eigen::Vector3d(0.0, 1.0, -2.0)};
  ValueIterationOptions o;
  o.tolerance = 1e-13;
  const auto soft = SolveSoftValueIteration(mdp, r, o);
  const double lse = std::log(std::exp(0.0) + std::exp(1.0) + std::exp(-2.0));
  EXPECT_NEAR(soft.values[0], lse / 0.2, 1e-10);
  EXPECT_NEAR(soft.policy.Probability(0, 1), std::exp(1.0 - lse), 1e-12);
}

TEST(SoftValueIteration, IsASoftBellmanFixedPointWithNormalisedPolicy) {
  const TabularMdp mdp = RandomMdp(50, 3, 3, 4, 0.95, 31);
  const Reward r = LinearReward(mdp, RandomVector(4, 32, -3, 3));
  ValueIterationOptions o;
  o.tolerance = 1e-11;
  const auto soft = SolveSoftValueIteration(mdp, r, o);
  ASSERT_TRUE(soft.converged);
  for (int s = 0; s < 50; ++s) {
    EXPECT_NEAR(LogSumExp(soft.q.row(s).data(), 3), soft.values[s], 1e-8);
    EXPECT_NEAR(soft.policy.Probabilities().row(s).sum(), 1.0, 1e-12);
  }
}

TEST(SoftValueIteration, LargeRewardsDoNotOverflow) {
  const TabularMdp mdp = RandomMdp(20, 3, 2, 2, 0.9, 41);
  const Reward r = LinearReward(mdp, Eigen::Vector2d(800.0, -900.0));
  const auto soft = SolveSoftValueIteration(mdp, r);
  ASSERT_TRUE(soft.converged);
  EXPECT_TRUE(soft.values.allFinite());
  EXPECT_TRUE(soft.policy.Probabilities().allFinite());
}

// Brute force over every (a_0, s_1, a_1, ..., a_{H-1}) sequence of a tiny MDP.
double BruteForceSoft(const TabularMdp& mdp, const Reward& r, StateId s, int steps, bool causal) {
  const int A = mdp.num_actions();
  if (steps == 0) return 0.0;
  std::vector<double> q(A);
  for (int a = 0; a < A; ++a) {
    const auto succ = mdp.transitions.Successors(s);
    double expected = 0.0, expected_exp = 0.0;
    for (size_t j = 0; j < succ.size(); ++j) {
      const double p = mdp.transitions.Probability(s, a, static_cast<int>(j));
      const double v = BruteForceSoft(mdp, r, succ[j], steps - 1, causal);
      expected += p * v;
      expected_exp += p * std::exp(v);
    }
    q[a] = r.At(s, a, A) + (causal ? expected : std::log(expected_exp));
  }
  return LogSumExp(q.data(), A);
}

TEST(FiniteHorizon, SoftBackupsMatchBruteForce) {
  const TabularMdp mdp = RandomMdp(4, 2, 2, 2, 0.9, 51);
  const Reward r = LinearReward(mdp, Eigen::Vector2d(0.7, -1.3));
  const int H = 4;
  const auto causal = SolveFiniteHorizon(mdp, r, H, Backup::kSoftCausal);
  const auto optimistic = SolveFiniteHorizon(mdp, r, H, Backup::kSoftOptimistic);
  for (StateId s = 0; s < 4; ++s) {
    EXPECT_NEAR(causal.values[0][s], BruteForceSoft(mdp, r, s, H, true), 1e-12);
    EXPECT_NEAR(optimistic.values[0][s], BruteForceSoft(mdp, r, s, H, false), 1e-12);
  }
  // Jensen: log E[exp V] ≥ E[V], so the optimistic backup is never below the causal one
  EXPECT_TRUE((optimistic.values[0].array() >= causal.values[0].array() - 1e-12).all());
}

TEST(FiniteHorizon, MaxBackupIsTheBestPathOfADeterministicChain) {
  // chain 0 → 1 → 2 (action 0 moves right, action 1 stays); rewards 0, 1, 5
  const TabularMdp mdp = FromDense({{{0, 1, 0}, {1, 0, 0}}, {{0, 0, 1}, {0, 1, 0}}, {{0, 0, 1}, {0, 0, 1}}}, 1.0);
  Reward r{Eigen::Vector3d(0.0, 1.0, 5.0), {}};
  const auto fh = SolveFiniteHorizon(mdp, r, 3, Backup::kMax);
  EXPECT_DOUBLE_EQ(fh.values[0][0], 0.0 + 1.0 + 5.0);
  EXPECT_DOUBLE_EQ(fh.values[0][2], 15.0);
  EXPECT_EQ(fh.policy.steps[0].Action(0), 0);
  EXPECT_EQ(fh.policy.steps.size(), 3u);
}

TEST(EvaluatePolicy, MatchesTheGeometricSeries) {
  const TabularMdp mdp = TwoStates();
  const Policy stay = Policy::Deterministic({0, 0}, 2);
  const auto v = EvaluatePolicy(mdp, Reward{Eigen::Vector2d(1.0, 2.0), {}}, stay);
  ASSERT_TRUE(v.ok());
  EXPECT_NEAR((*v)[0], 10.0, 1e-12);
  EXPECT_NEAR((*v)[1], 20.0, 1e-12);
}

}  // namespace
}  // namespace apprentice::engine
