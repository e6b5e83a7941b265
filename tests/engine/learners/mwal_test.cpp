#include "engine/learners/mwal.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/learners/tabular_planner.h"
#include "engine/solvers.h"
#include "engine/visitation.h"
#include "tasks/gridworld/gridworld.h"

namespace apprentice::learners {
namespace {

namespace gw = tasks::gridworld;

TEST(Mwal, MultiplicativeWeightsBoundAndGameValueHoldOnARealRun) {
  // 16 × 16 world, 4 × 4 macro-cells (k = 16), exact expert μ_E (scaled)
  const gw::GridWorld grid = gw::AbbeelNgWorld(2, 16, 4);
  const engine::TabularMdp mdp = gw::BuildMdp(grid).value();
  engine::ValueIterationOptions o;
  o.tolerance = 1e-10;
  const auto vi = engine::SolveValueIteration(mdp, engine::LinearReward(mdp, grid.true_weights), o);
  const Eigen::VectorXd mu_e = engine::FeatureExpectations(mdp, vi.greedy).value() * (1.0 - mdp.gamma);
  TabularPlanner planner(mdp);
  MwalOptions options;
  options.iterations = 60;
  auto learner = MwalLearner::Create(planner, mu_e, options).value();
  ASSERT_TRUE(RunToCompletion(*learner, {}).ok());
  const auto& h = learner->History();
  ASSERT_EQ(h.size(), 60u);
  const double k = 16.0, T = 60.0;
  const double beta = learner->Beta();
  EXPECT_NEAR(beta, 1.0 / (1.0 + std::sqrt(2.0 * std::log(k) / T)), 1e-15);

  // Freund & Schapire 1999, Thm 1 (the bound MWAL's analysis rests on), with G(t) ∈ [0, 1]:
  // Σ_t w_t·G(t) ≤ a_β min_i Σ_t G_i(t) + c_β ln k,  a_β = ln(1/β)/(1−β), c_β = 1/(1−β)
  Eigen::VectorXd g_sum = Eigen::VectorXd::Zero(16);
  double wg = 0.0;
  for (const auto& r : h) {
    const Eigen::VectorXd g = ((r->mu - mu_e).array() + 2.0).matrix() / 4.0;
    EXPECT_NEAR(r->Extra("wG"), r->weights.dot(g), 1e-12);
    EXPECT_NEAR(r->weights.sum(), 1.0, 1e-12);
    EXPECT_GE(r->weights.minCoeff(), 0.0);
    g_sum += g;
    wg += r->weights.dot(g);
    // each π_t is a best response: no worse than the expert under w_t
    EXPECT_GE(r->weights.dot(r->mu - mu_e), -1e-7);
  }
  const double a_beta = std::log(1.0 / beta) / (1.0 - beta), c_beta = 1.0 / (1.0 - beta);
  EXPECT_LE(wg, a_beta * g_sum.minCoeff() + c_beta * std::log(k) + 1e-9);
  // hence (best responses: Σ w·G ≥ T/2) the mixture's worst feature gap is bounded below
  const LearnedResult learned = learner->Learned();
  const double bound = 4.0 * ((T / 2.0 - c_beta * std::log(k)) / a_beta) / T - 2.0;
  EXPECT_GE((learned.mu_mix - mu_e).minCoeff(), bound - 1e-9);
  EXPECT_NEAR(h.back()->objective, (learned.mu_mix - mu_e).minCoeff(), 1e-12);
  EXPECT_NEAR(learned.lambda.sum(), 1.0, 1e-12);
  EXPECT_EQ(learned.lambda.size(), 60);
  // the learned mixture is worth nearly the expert's value under w*
  EXPECT_GT(grid.true_weights.dot(learned.mu_mix), 0.8 * grid.true_weights.dot(mu_e));
}

TEST(Mwal, RejectsBadInput) {
  const gw::GridWorld grid = gw::AbbeelNgWorld(2, 8, 4);
  const engine::TabularMdp mdp = gw::BuildMdp(grid).value();
  TabularPlanner planner(mdp);
  const Eigen::VectorXd mu = Eigen::VectorXd::Constant(4, 0.25);
  MwalOptions o;
  o.iterations = 0;
  EXPECT_FALSE(MwalLearner::Create(planner, mu, o).ok());
  EXPECT_FALSE(MwalLearner::Create(planner, Eigen::VectorXd::Zero(4), {}).ok());
  EXPECT_FALSE(MwalLearner::Create(planner, Eigen::VectorXd::Constant(4, 2.0), {}).ok());
  EXPECT_TRUE(MwalLearner::Create(planner, mu, {}).ok());
}

}  // namespace
}  // namespace apprentice::learners
