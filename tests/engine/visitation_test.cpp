#include "engine/visitation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "engine/solvers.h"
#include "engine/trajectory.h"
#include "tests/engine/test_mdps.h"

namespace apprentice::engine {
namespace {

using testing::RandomMdp;
using testing::RandomVector;

Policy RandomStochasticPolicy(int S, int A, uint64_t seed) {
  Rng rng(seed);
  PolicyTable p(S, A);
  for (int s = 0; s < S; ++s) {
    for (int a = 0; a < A; ++a) p(s, a) = 0.05 + rng.Uniform();
    p.row(s) /= p.row(s).sum();
  }
  return Policy::Stochastic(p);
}

TEST(DiscountedVisitation, SumsToOneOverOneMinusGamma) {
  const TabularMdp mdp = RandomMdp(70, 3, 3, 2, 0.99, 1);
  const Policy pi = RandomStochasticPolicy(70, 3, 2);
  const auto d = DiscountedStateVisitation(mdp, pi);
  ASSERT_TRUE(d.ok());
  EXPECT_NEAR(d->sum(), 100.0, 1e-9);
  EXPECT_TRUE((d->array() >= -1e-12).all());
}

TEST(DiscountedVisitation, ExactAndIterativeAgree) {
  const TabularMdp mdp = RandomMdp(50, 2, 3, 2, 0.9, 3);
  const Policy pi = RandomStochasticPolicy(50, 2, 4);
  VisitationOptions it;
  it.method = VisitationMethod::kIterative;
  it.tolerance = 1e-13;
  const auto a = DiscountedStateVisitation(mdp, pi);
  const auto b = DiscountedStateVisitation(mdp, pi, it);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_LT((*a - *b).lpNorm<1>(), 1e-10);
}

// kExact is iterative (BiCGSTAB–SGS to round-off); kDirect is sparse LU, nothing shared but the MDP
TEST(DiscountedVisitation, ExactMatchesTheDirectSolveToRoundOff) {
  for (const double gamma : {0.9, 0.99, 0.999}) {
    TabularMdp mdp = RandomMdp(600, 4, 3, 2, gamma, 21);
    mdp.terminal.assign(600, 0);
    for (StateId s = 0; s < 600; s += 37) mdp.terminal[static_cast<size_t>(s)] = 1;
    const Policy stochastic = RandomStochasticPolicy(600, 4, 22);
    std::vector<ActionId> actions(600);
    for (int s = 0; s < 600; ++s) actions[static_cast<size_t>(s)] = static_cast<ActionId>(s % 4);
    const Policy deterministic = Policy::Deterministic(actions, 4);
    for (const Policy* pi : {&stochastic, &deterministic}) {
      SCOPED_TRACE(::testing::Message() << "gamma " << gamma << (pi == &stochastic ? " stochastic" : " deterministic"));
      VisitationOptions direct;
      direct.method = VisitationMethod::kDirect;
      const auto exact = DiscountedStateVisitation(mdp, *pi);
      const auto lu = DiscountedStateVisitation(mdp, *pi, direct);
      ASSERT_TRUE(exact.ok() && lu.ok());
      EXPECT_LT((*exact - *lu).norm() / lu->norm(), 1e-12);
      // and policy evaluation (the same solver on the transposed system) against LU's occupancy:
      // D·V^π = w·μ(π)
      const Eigen::VectorXd w = RandomVector(2, 23);
      const auto v = EvaluatePolicy(mdp, LinearReward(mdp, w), *pi);
      ASSERT_TRUE(v.ok());
      const double by_occupancy = w.dot(FeatureExpectationsFromVisitation(mdp, *lu, *pi));
      EXPECT_NEAR(mdp.initial.dot(*v), by_occupancy, 1e-11 * std::max(1.0, std::abs(by_occupancy)));
    }
  }
}

TEST(FeatureExpectations, ValueIsWeightsDotMu) {
  // V_w(π) = D·V^π = w·μ(π): policy evaluation and visitation are independent computations
  TabularMdp mdp = RandomMdp(60, 3, 3, 4, 0.95, 5);
  const Policy pi = RandomStochasticPolicy(60, 3, 6);
  const Eigen::VectorXd w = RandomVector(4, 7);
  const auto mu = FeatureExpectations(mdp, pi);
  const auto v = EvaluatePolicy(mdp, LinearReward(mdp, w), pi);
  ASSERT_TRUE(mu.ok() && v.ok());
  EXPECT_NEAR(w.dot(*mu), mdp.initial.dot(*v), 1e-9);
}

TEST(FeatureExpectations, IncludeStateActionFeatures) {
  TabularMdp mdp = RandomMdp(30, 2, 2, 3, 0.9, 8);
  mdp.state_action_features.resize(60, 3);
  Rng rng(9);
  for (int row = 0; row < 60; ++row) mdp.state_action_features.insert(row, row % 3) = rng.Uniform();
  mdp.state_action_features.makeCompressed();
  const Policy pi = RandomStochasticPolicy(30, 2, 10);
  const Eigen::VectorXd w = RandomVector(3, 11);
  const auto mu = FeatureExpectations(mdp, pi);
  const auto v = EvaluatePolicy(mdp, LinearReward(mdp, w), pi);
  ASSERT_TRUE(mu.ok() && v.ok());
  EXPECT_NEAR(w.dot(*mu), mdp.initial.dot(*v), 1e-9);
}

TEST(FeatureExpectations, TerminalStatesCountOnce) {
  // 0 → 1 deterministically; 1 is terminal: d = (1, γ)
  TabularMdp mdp = testing::FromDense({{{0, 1}}, {{0, 1}}}, 0.9);
  mdp.terminal = {0, 1};
  mdp.initial = Eigen::Vector2d(1.0, 0.0);
  const auto d = DiscountedStateVisitation(mdp, Policy::Deterministic({0, 0}, 1));
  ASSERT_TRUE(d.ok());
  EXPECT_NEAR((*d)[0], 1.0, 1e-12);
  EXPECT_NEAR((*d)[1], 0.9, 1e-12);
}

TEST(FeatureExpectations, MonteCarloAgreesWithinFiveStandardErrors) {
  const TabularMdp mdp = RandomMdp(25, 3, 3, 2, 0.9, 12);
  const Policy pi = RandomStochasticPolicy(25, 3, 13);
  const auto exact = FeatureExpectations(mdp, pi);
  ASSERT_TRUE(exact.ok());
  const int n = 20000;
  const int length = HorizonForTail(0.9, 1e-6);  // dropped tail ≤ 1e-6
  const auto rollouts = SampleTrajectories(mdp, pi, n, length, 14);
  Eigen::MatrixXd per(n, 2);
  for (int i = 0; i < n; ++i) {
    double weight = 1.0;
    Eigen::Vector2d acc = Eigen::Vector2d::Zero();
    for (StateId s : rollouts[i].states) {
      acc += weight * Eigen::MatrixXd(mdp.state_features.row(s)).transpose();
      weight *= 0.9;
    }
    per.row(i) = acc.transpose();
  }
  const Eigen::Vector2d mean = per.colwise().mean();
  for (int k = 0; k < 2; ++k) {
    const double var = (per.col(k).array() - mean[k]).square().sum() / (n - 1);
    const double se = std::sqrt(var / n);
    EXPECT_LT(std::abs(mean[k] - (*exact)[k]), 5 * se + 1e-6) << "feature " << k << " se " << se;
  }
  // the library's own estimator gives the same mean for the same seed
  const Eigen::VectorXd mc = MonteCarloFeatureExpectations(mdp, pi, n, length, 14);
  EXPECT_LT((mc - mean).cwiseAbs().maxCoeff(), 1e-10);  // summation order differs
}

// Brute force: Σ over every state path of length H of P(path)·[count of s in the path].
void Enumerate(const TabularMdp& mdp, const Policy& pi, StateId s, double prob, int left,
               Eigen::VectorXd& counts) {
  counts[s] += prob;
  if (left == 1 || mdp.IsTerminal(s)) return;
  const auto succ = mdp.transitions.Successors(s);
  for (int a = 0; a < mdp.num_actions(); ++a)
    for (size_t j = 0; j < succ.size(); ++j) {
      const double p = pi.Probability(s, a) * mdp.transitions.Probability(s, a, static_cast<int>(j));
      if (p > 0) Enumerate(mdp, pi, succ[j], prob * p, left - 1, counts);
    }
}

TEST(FiniteHorizonVisitation, MatchesPathEnumeration) {
  TabularMdp mdp = RandomMdp(5, 2, 2, 2, 0.9, 15);
  mdp.terminal = {0, 0, 0, 0, 1};
  const Policy pi = RandomStochasticPolicy(5, 2, 16);
  const int H = 6;
  Eigen::VectorXd brute = Eigen::VectorXd::Zero(5);
  for (StateId s = 0; s < 5; ++s) Enumerate(mdp, pi, s, mdp.initial[s], H, brute);
  TimeVaryingPolicy tv;
  tv.steps.assign(H, pi);
  const Eigen::VectorXd d = FiniteHorizonStateVisitation(mdp, tv);
  EXPECT_LT((d - brute).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((FiniteHorizonStateVisitation(mdp, pi, H) - brute).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(FiniteHorizonVisitation, SumsToTheHorizonWithoutTerminals) {
  const TabularMdp mdp = RandomMdp(40, 3, 2, 2, 0.9, 17);
  const Policy pi = RandomStochasticPolicy(40, 3, 18);
  std::vector<Eigen::VectorXd> steps;
  TimeVaryingPolicy tv;
  tv.steps.assign(12, pi);
  const Eigen::VectorXd d = FiniteHorizonStateVisitation(mdp, tv, {}, 1.0, &steps);
  EXPECT_NEAR(d.sum(), 12.0, 1e-10);
  ASSERT_EQ(steps.size(), 12u);
  for (const auto& dt : steps) EXPECT_NEAR(dt.sum(), 1.0, 1e-12);
}

TEST(StateActionVisitation, RowsSumToStateVisitation) {
  const TabularMdp mdp = RandomMdp(20, 3, 2, 2, 0.9, 19);
  const Policy pi = RandomStochasticPolicy(20, 3, 20);
  const auto d = DiscountedStateVisitation(mdp, pi);
  ASSERT_TRUE(d.ok());
  const PolicyTable dsa = StateActionVisitation(*d, pi);
  EXPECT_LT((dsa.rowwise().sum() - *d).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace apprentice::engine
