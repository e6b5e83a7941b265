#include "engine/learners/tabular_planner.h"

#include <gtest/gtest.h>

#include "engine/solvers.h"
#include "engine/visitation.h"
#include "tasks/gridworld/gridworld.h"
#include "tests/engine/test_mdps.h"

namespace apprentice::learners {
namespace {

namespace gw = tasks::gridworld;

// Policy iteration (the default) against value iteration to 1e-12 and the engine's exact (sparse
// LU) feature expectations, over a sequence of weights (so the warm start is exercised too).
void ExpectAgreesWithValueIteration(const engine::TabularMdp& mdp, int rounds, uint64_t seed) {
  TabularPlanner pi_planner(mdp);
  TabularPlannerOptions vi_options;
  vi_options.method = PlannerMethod::kValueIteration;
  vi_options.tolerance = 1e-12;
  TabularPlanner vi_planner(mdp, vi_options);
  for (int round = 0; round < rounds; ++round) {
    SCOPED_TRACE(round);
    const Eigen::VectorXd w = engine::testing::RandomVector(mdp.num_features(), seed + round);
    const BestResponse a = pi_planner.Solve(w, {}).value();
    const BestResponse b = vi_planner.Solve(w, {}).value();
    EXPECT_EQ(a.policy->Actions(), b.policy->Actions());
    EXPECT_NEAR(a.value, b.value, 1e-9);
    const Eigen::VectorXd exact = engine::FeatureExpectations(mdp, *a.policy).value() * (1.0 - mdp.gamma);
    EXPECT_LT((a.mu - exact).cwiseAbs().maxCoeff(), 1e-10);
    // the value is w·μ (scaled), independently
    EXPECT_NEAR(a.value, w.normalized().dot(a.mu) * w.norm(), 1e-9);
  }
}

TEST(TabularPlanner, PolicyIterationMatchesValueIterationOnRandomMdps) {
  ExpectAgreesWithValueIteration(engine::testing::RandomMdp(50, 4, 3, 5, 0.95, 3), 5, 10);
}

TEST(TabularPlanner, PolicyIterationMatchesValueIterationOnTheGridworld) {
  const engine::TabularMdp mdp = gw::BuildMdp(gw::AbbeelNgWorld(1, 16, 4)).value();
  ExpectAgreesWithValueIteration(mdp, 4, 20);
}

TEST(TabularPlanner, LossAugmentedPlanAddsTheLoss) {
  const engine::TabularMdp mdp = engine::testing::RandomMdp(30, 3, 3, 4, 0.9, 4);
  TabularPlanner planner(mdp);
  const Eigen::VectorXd w = engine::testing::RandomVector(4, 5);
  const Eigen::VectorXd loss = engine::testing::RandomVector(30, 6, 0.0, 1.0);
  const BestResponse br = planner.SolveLossAugmented(w, loss, {}).value();
  // optimal for w·φ + l: value iteration on that reward gives the same value
  engine::Reward r = engine::LinearReward(mdp, w);
  r.state += loss;
  engine::ValueIterationOptions o;
  o.tolerance = 1e-12;
  const auto vi = engine::SolveValueIteration(mdp, r, o);
  EXPECT_NEAR(br.value, (1.0 - mdp.gamma) * mdp.initial.dot(vi.values), 1e-9);
  EXPECT_NEAR(br.value, w.dot(br.mu) + br.loss, 1e-9);
  EXPECT_FALSE(planner.SolveLossAugmented(w, Eigen::VectorXd::Zero(3), {}).ok());
}

}  // namespace
}  // namespace apprentice::learners
