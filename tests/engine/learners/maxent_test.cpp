#include "engine/learners/maxent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "engine/solvers.h"
#include "engine/visitation.h"
#include "engine/trajectory.h"
#include "tasks/gridworld/gridworld.h"
#include "tests/engine/test_mdps.h"

namespace apprentice::learners {
namespace {

namespace gw = tasks::gridworld;

// A 3 × 3 grid with a terminal goal at (2, 2) and k = 3 random features.
engine::TabularMdp SmallGrid(double slip, uint64_t seed) {
  gw::GridWorld g;
  g.width = g.height = 3;
  g.slip = slip;
  g.goal = gw::Cell{2, 2};
  engine::TabularMdp mdp = gw::BuildMdp(g).value();
  engine::Rng rng(seed);
  mdp.state_features.resize(9, 3);
  for (int s = 0; s < 9; ++s)
    for (int i = 0; i < 3; ++i) mdp.state_features.insert(s, i) = rng.Uniform();
  mdp.state_features.makeCompressed();
  mdp.feature_names = {"a", "b", "c"};
  return mdp;
}

std::vector<engine::Trajectory> SomeDemos() {
  // east, east, north, north from (0, 0); north, east, ... from (0, 1); a short one at the goal's side
  return {{{0, 1, 2, 5, 8}, {0, 0, 1, 1}}, {{3, 4, 5, 8}, {0, 0, 1}}, {{7, 8}, {0}}, {{0, 3, 6, 7, 8}, {1, 1, 0, 0}}};
}

// Brute force over every path of at most T states (actions and successors), stopping at a terminal
// state: per start s_0, P(ζ | s_0) ∝ exp(θ·f_ζ) Π P(s'|s, a); returns Σ_{s_0} D(s_0) E[counts | s_0].
Eigen::VectorXd BruteForceVisitation(const engine::TabularMdp& mdp, const Eigen::VectorXd& theta,
                                     int T, const Eigen::VectorXd& start, bool require_terminal) {
  const Eigen::VectorXd r = mdp.state_features * theta;
  const int S = mdp.num_states();
  Eigen::VectorXd total = Eigen::VectorXd::Zero(S);
  for (int s0 = 0; s0 < S; ++s0) {
    if (start[s0] == 0.0) continue;
    double z = 0.0;
    Eigen::VectorXd counts = Eigen::VectorXd::Zero(S);
    std::vector<int> path{s0};
    std::function<void(double, double)> walk = [&](double log_w, double prob) {
      const int s = path.back();
      const bool end = mdp.IsTerminal(s) || static_cast<int>(path.size()) == T;
      if (end) {
        if (require_terminal && !mdp.IsTerminal(s)) return;
        const double w = prob * std::exp(log_w);
        z += w;
        for (int x : path) counts[x] += w;
        return;
      }
      const auto succ = mdp.transitions.Successors(s);
      for (int a = 0; a < mdp.num_actions(); ++a)
        for (size_t j = 0; j < succ.size(); ++j) {
          const double p = mdp.transitions.Probability(s, a, static_cast<int>(j));
          if (p == 0.0) continue;
          path.push_back(succ[j]);
          walk(log_w + r[succ[j]], prob * p);
          path.pop_back();
        }
    };
    walk(r[s0], 1.0);
    total += start[s0] * counts / z;
  }
  return total;
}

struct BruteCase {
  double slip;
  bool require_terminal;
};
class MaxEntBruteForce : public ::testing::TestWithParam<BruteCase> {};

TEST_P(MaxEntBruteForce, VisitationAndGradientMatchPathEnumeration) {
  const engine::TabularMdp mdp = SmallGrid(GetParam().slip, 3);
  MaxEntOptions o;
  o.variant = MaxEntVariant::kMaxEnt;
  o.horizon = 5;
  o.require_terminal = GetParam().require_terminal;
  auto learner = MaxEntLearner::Create(mdp, SomeDemos(), o).value();
  for (uint64_t seed : {1, 2, 3}) {
    const Eigen::VectorXd theta = engine::testing::RandomVector(3, seed, -2.0, 2.0);
    const MaxEntPass pass = learner->Pass(theta, {}, {}).value();
    const Eigen::VectorXd brute = BruteForceVisitation(mdp, theta, 5, learner->Start(), o.require_terminal);
    EXPECT_LT((pass.visitation - brute).cwiseAbs().maxCoeff(), 1e-10);
    const Eigen::VectorXd grad = learner->DemoFeatures() - pass.expected;
    const Eigen::VectorXd brute_grad = learner->DemoFeatures() - mdp.state_features.transpose() * brute;
    EXPECT_LT((grad - brute_grad).cwiseAbs().maxCoeff(), 1e-9);
    // ∇ is the gradient of the log-likelihood: central finite differences
    for (int i = 0; i < 3; ++i) {
      const double h = 1e-5;
      Eigen::VectorXd tp = theta, tm = theta;
      tp[i] += h;
      tm[i] -= h;
      const double fd = (learner->LogLikelihood(tp, learner->Pass(tp, {}, {}).value()) -
                         learner->LogLikelihood(tm, learner->Pass(tm, {}, {}).value())) / (2 * h);
      EXPECT_NEAR(fd, grad[i], 1e-6 * std::max(1.0, std::abs(grad[i])));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, MaxEntBruteForce,
                         ::testing::Values(BruteCase{0.0, false}, BruteCase{0.0, true},
                                           BruteCase{0.2, false}, BruteCase{0.2, true}));

// Every learner's records share the run's units of μ (issue: MaxEnt 2008 recorded undiscounted
// counts beside a discounted, (1−γ)-scaled μ_E). The 2008 variant's record μ is the discounted,
// scaled feature expectation of its policy from the demonstrations' starts: checked against a Monte
// Carlo estimate (independent of the visitation code) and against μ_E's scale.
TEST(MaxEnt, RecordsMuInTheUnitsOfTheRunsMuE) {
  engine::TabularMdp mdp = SmallGrid(0.2, 3);
  for (int visitation_horizon : {0, 4}) {
    MaxEntOptions o;
    o.variant = visitation_horizon ? MaxEntVariant::kMaxCausalEnt : MaxEntVariant::kMaxEnt;
    o.visitation_horizon = visitation_horizon;
    o.horizon = 5;
    auto learner = MaxEntLearner::Create(mdp, SomeDemos(), o).value();
    const auto record = learner->Step({}).value();
    const LearnedResult learned = learner->Learned();
    ASSERT_EQ(learned.policies.size(), 1u);
    engine::TabularMdp from_demo_starts = mdp;
    from_demo_starts.initial = learner->Start();
    const Eigen::VectorXd mc =
        engine::MonteCarloFeatureExpectations(from_demo_starts, *learned.policies[0], 20000, 2500, 7) * (1.0 - mdp.gamma);
    EXPECT_LT((record->mu - mc).cwiseAbs().maxCoeff(), 0.02) << record->mu.transpose() << " vs MC " << mc.transpose();
    engine::EmpiricalOptions eo;
    eo.gamma = mdp.gamma;
    eo.scale = true;
    const Eigen::VectorXd mu_e = engine::EmpiricalFeatureExpectations(mdp, SomeDemos(), eo).value().mu;
    // features in [0, 1]: scaled μ lies in [0, 1]^k like μ_E (undiscounted counts reach ~4)
    EXPECT_LE(record->mu.maxCoeff(), 1.0);
    EXPECT_LE(mu_e.maxCoeff(), 1.0);
    EXPECT_TRUE(learned.mu_mix.isApprox(record->mu));
  }
}

// Ziebart et al. 2008 §4 (label bias): from A, a0 leads to X and one path on to the goal B; a1 leads
// to C, from which two actions reach B. X's other action leads to a dead end Y, so only three paths
// reach B in three states, all with equal reward. MaxEnt: 1/3 each; the action-local softmax of
// Q*(s, a): 1/2 for A → X, 1/4 for each path through C.
TEST(MaxEnt, LabelBiasExample) {
  enum { A, X, C, B, Y };
  engine::TransitionsBuilder tb(5, 2);
  tb.Add(A, 0, X, 1.0);
  tb.Add(A, 1, C, 1.0);
  tb.Add(X, 0, B, 1.0);
  tb.Add(X, 1, Y, 1.0);
  tb.Add(C, 0, B, 1.0);
  tb.Add(C, 1, B, 1.0);
  for (int a = 0; a < 2; ++a) tb.Add(B, a, B, 1.0), tb.Add(Y, a, Y, 1.0);
  engine::TabularMdp mdp;
  mdp.transitions = std::move(tb).Build().value();
  mdp.state_features.resize(5, 1);
  mdp.state_features.insert(B, 0) = 1.0;  // reaching the goal is all that is rewarded
  mdp.state_features.makeCompressed();
  mdp.feature_names = {"goal"};
  mdp.initial = Eigen::VectorXd::Unit(5, A);
  mdp.terminal = {0, 0, 0, 1, 0};
  mdp.gamma = 0.9;
  MaxEntOptions o;
  o.variant = MaxEntVariant::kMaxEnt;
  o.horizon = 3;
  o.require_terminal = true;
  auto learner = MaxEntLearner::Create(mdp, {{{A, C, B}, {1, 0}}}, o).value();
  const Eigen::VectorXd theta = Eigen::VectorXd::Constant(1, 0.7);
  const MaxEntPass pass = learner->Pass(theta, {}, {}).value();
  const engine::Policy& pi0 = pass.policy.steps[0];
  const engine::Policy& pi1 = pass.policy.steps[1];
  const double p_x = pi0.Probability(A, 0) * pi1.Probability(X, 0);
  const double p_c0 = pi0.Probability(A, 1) * pi1.Probability(C, 0);
  const double p_c1 = pi0.Probability(A, 1) * pi1.Probability(C, 1);
  EXPECT_NEAR(p_x, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(p_c0, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(p_c1, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(pi1.Probability(X, 1), 0.0, 1e-12);  // the dead end gets nothing
  // the action-local alternative, from the hard-max values of the same finite problem
  const engine::Reward r = engine::LinearReward(mdp, theta);
  const auto hard = engine::SolveFiniteHorizon(mdp, r, 2, engine::Backup::kMax);
  auto local = [&](int s, int a) {
    // Q*(s, a) over two steps: r(s) + V*_1(next); with the dead end worth −∞ (it never reaches B)
    const double q0 = r.state[s] + hard.values[1][mdp.transitions.Successors(s)[0]];
    (void)q0;
    std::vector<double> q(2);
    for (int b = 0; b < 2; ++b) {
      const auto succ = mdp.transitions.Successors(s);
      engine::StateId next = -1;
      for (size_t j = 0; j < succ.size(); ++j)
        if (mdp.transitions.Probability(s, b, static_cast<int>(j)) == 1.0) next = succ[j];
      q[b] = next == Y ? -INFINITY : (next == B ? r.state[B] : hard.values[1][next]);
    }
    return std::exp(q[a] - std::log(std::exp(q[0]) + std::exp(q[1])));
  };
  EXPECT_NEAR(local(A, 0) * local(X, 0), 0.5, 1e-12);
  EXPECT_NEAR(local(A, 1) * local(C, 0), 0.25, 1e-12);
  EXPECT_NEAR(local(A, 1) * local(C, 1), 0.25, 1e-12);
}

TEST(MaxCausalEnt, FitsSampledDemonstrationsToZeroGradient) {
  // 200 rollouts of the soft-optimal policy at θ_true on a random MDP; gradient ascent drives
  // ‖μ_D − μ_θ‖ below 1e-6 (the discounted objective is concave in θ)
  engine::TabularMdp mdp = engine::testing::RandomMdp(12, 3, 3, 3, 0.8, 5);
  mdp.feature_names = {"a", "b", "c"};
  const Eigen::VectorXd theta_true = engine::testing::RandomVector(3, 6);
  const auto soft = engine::SolveSoftValueIteration(mdp, engine::LinearReward(mdp, theta_true), {});
  const auto demos = engine::SampleTrajectories(mdp, soft.policy, 200, 120, 7);
  MaxEntOptions o;
  o.variant = MaxEntVariant::kMaxCausalEnt;
  o.optimizer = MaxEntOptimizer::kGradientAscent;
  o.learning_rate = 5.0;
  o.gradient_tolerance = 1e-6;
  o.max_iterations = 2000;
  o.soft_vi_tolerance = 1e-12;
  auto learner = MaxEntLearner::Create(mdp, demos, o).value();
  ASSERT_TRUE(RunToCompletion(*learner, {}).ok());
  const auto& history = learner->History();
  EXPECT_TRUE(history.back()->converged) << history.back()->objective << " after " << history.size();
  EXPECT_LT(history.back()->objective, 1e-6);
  // the log-likelihood of the fit is at least that of the truth (up to the tail of 120 steps)
  EXPECT_GT(history.back()->Extra("log_likelihood"), history.front()->Extra("log_likelihood"));
}

TEST(MaxEnt, RejectsBadInputAndCancels) {
  const engine::TabularMdp mdp = SmallGrid(0.0, 4);
  MaxEntOptions o;
  EXPECT_FALSE(MaxEntLearner::Create(mdp, {}, o).ok());
  MaxEntOptions bad = o;
  bad.gradient_tolerance = 0.0;
  EXPECT_FALSE(MaxEntLearner::Create(mdp, SomeDemos(), bad).ok());
  bad = o;
  bad.max_iterations = 0;
  EXPECT_FALSE(MaxEntLearner::Create(mdp, SomeDemos(), bad).ok());
  engine::TabularMdp zero = mdp;
  zero.state_features.setZero();
  const auto z = MaxEntLearner::Create(zero, SomeDemos(), o);
  ASSERT_FALSE(z.ok());
  EXPECT_NE(z.error().message.find("all zero"), std::string::npos);
  // unreachable goal: two states is too short to reach (2, 2) from (0, 0)
  MaxEntOptions goal = o;
  goal.variant = MaxEntVariant::kMaxEnt;
  goal.require_terminal = true;
  goal.horizon = 2;
  const auto g = MaxEntLearner::Create(mdp, {{{7, 8}, {0}}, {{0, 1}, {0}}}, goal);
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.error().message.find("terminal"), std::string::npos);
  // cancellation
  auto learner = MaxEntLearner::Create(mdp, SomeDemos(), o).value();
  std::stop_source source;
  source.request_stop();
  const auto r = learner->Step(source.get_token());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "cancelled");
  EXPECT_TRUE(learner->History().empty());
}

}  // namespace
}  // namespace apprentice::learners

namespace apprentice::learners {
namespace {

TEST(MaxCausalEnt, SoftPolicyIterationMatchesSoftValueIteration) {
  engine::TabularMdp mdp = engine::testing::RandomMdp(40, 3, 3, 4, 0.95, 8);
  mdp.feature_names = {"a", "b", "c", "d"};
  const auto demos = engine::SampleTrajectories(mdp, engine::Policy::Uniform(40, 3), 20, 50, 9);
  MaxEntOptions pi_options, vi_options;
  pi_options.soft_vi_tolerance = vi_options.soft_vi_tolerance = 1e-11;
  vi_options.soft_solver = SoftSolver::kValueIteration;
  auto a = MaxEntLearner::Create(mdp, demos, pi_options).value();
  auto b = MaxEntLearner::Create(mdp, demos, vi_options).value();
  for (uint64_t seed : {1, 2}) {
    const Eigen::VectorXd theta = engine::testing::RandomVector(4, seed, -3.0, 3.0);
    const MaxEntPass pa = a->Pass(theta, {}, {}).value();
    const MaxEntPass pb = b->Pass(theta, {}, {}).value();
    EXPECT_LT((pa.values - pb.values).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT((pa.expected - pb.expected).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT(pa.stats.sweeps, 30);  // Newton-like: a handful of evaluations
  }
  // the L-step forward pass (ref_irl.py's form) against the engine's visitation recursion
  MaxEntOptions finite = pi_options;
  finite.visitation_horizon = 7;
  auto c = MaxEntLearner::Create(mdp, demos, finite).value();
  const MaxEntPass pc = c->Pass(engine::testing::RandomVector(4, 3), {}, {}).value();
  const Eigen::VectorXd reference =
      engine::FiniteHorizonStateVisitation(mdp, pc.policy.steps[0], 7, c->Start());
  EXPECT_LT((pc.visitation - reference).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(pc.visitation.sum(), 7.0, 1e-12);
}

}  // namespace
}  // namespace apprentice::learners
