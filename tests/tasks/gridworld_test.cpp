#include "tasks/gridworld/gridworld.h"

#include <gtest/gtest.h>

#include "engine/solvers.h"
#include "engine/visitation.h"

namespace apprentice::tasks::gridworld {
namespace {

double P(const engine::TabularMdp& mdp, StateId s, int a, StateId next) {
  const auto succ = mdp.transitions.Successors(s);
  for (size_t j = 0; j < succ.size(); ++j)
    if (succ[j] == next) return mdp.transitions.Probability(s, a, static_cast<int>(j));
  return 0.0;
}

TEST(GridWorld, SlipFollowsTheDocumentedConvention) {
  GridWorld w;
  w.width = 5;
  w.height = 4;
  w.slip = 0.3;
  const auto mdp = BuildMdp(w);
  ASSERT_TRUE(mdp.ok()) << mdp.error().message;
  const StateId c = w.StateOf({2, 1});
  EXPECT_NEAR(P(*mdp, c, 0, w.StateOf({3, 1})), 0.7 + 0.075, 1e-15);  // east as intended
  EXPECT_NEAR(P(*mdp, c, 0, w.StateOf({2, 2})), 0.075, 1e-15);
  EXPECT_NEAR(P(*mdp, c, 0, w.StateOf({1, 1})), 0.075, 1e-15);
  EXPECT_NEAR(P(*mdp, c, 0, c), 0.0, 1e-15);
  // corner (0, 0), action west: west and south bump into the edge and stay
  const StateId corner = w.StateOf({0, 0});
  EXPECT_NEAR(P(*mdp, corner, 2, corner), 0.775 + 0.075, 1e-15);
  EXPECT_NEAR(P(*mdp, corner, 2, w.StateOf({1, 0})), 0.075, 1e-15);
}

TEST(GridWorld, FiveActionsIncludeStay) {
  GridWorld w;
  w.width = w.height = 3;
  w.num_actions = 5;
  const auto mdp = BuildMdp(w);
  ASSERT_TRUE(mdp.ok());
  EXPECT_DOUBLE_EQ(P(*mdp, 4, 4, 4), 1.0);
}

TEST(GridWorld, InteriorStatesShareOneProbabilityBlock) {
  GridWorld w;
  w.width = w.height = 64;
  w.slip = 0.3;
  const auto mdp = BuildMdp(w);
  ASSERT_TRUE(mdp.ok());
  // at most: interior, 4 edges, 4 corners (some coincide once successors are ordered)
  EXPECT_LE(mdp->transitions.NumBlocks(), 9);
  EXPECT_LT(mdp->transitions.MemoryBytes(), 64 * 64 * 40);
}

TEST(GridWorld, MacroCellFeaturesPartitionTheGrid) {
  GridWorld w = AbbeelNgWorld(3, 32, 4);
  const auto mdp = BuildMdp(w);
  ASSERT_TRUE(mdp.ok());
  ASSERT_EQ(mdp->num_features(), 64);
  const Eigen::MatrixXd phi(mdp->state_features);
  EXPECT_TRUE(((phi.rowwise().sum().array() - 1.0).abs() < 1e-15).all());
  EXPECT_TRUE(((phi.colwise().sum().array() - 16.0).abs() < 1e-15).all());
  EXPECT_EQ(phi(w.StateOf({5, 9}), 2 * 8 + 1), 1.0);
  EXPECT_EQ(mdp->feature_names[2 * 8 + 1], "macro(1,2)");
}

TEST(AbbeelNgWorld, HasSparseL1NormalisedWeightsAndIsSeeded) {
  const GridWorld a = AbbeelNgWorld(7);
  EXPECT_EQ(a.width, 128);
  EXPECT_EQ(a.NumFeatures(), 64);
  EXPECT_DOUBLE_EQ(a.slip, 0.3);
  EXPECT_DOUBLE_EQ(a.gamma, 0.99);
  EXPECT_NEAR(a.true_weights.lpNorm<1>(), 1.0, 1e-12);
  EXPECT_TRUE((a.true_weights.array() >= 0).all());
  EXPECT_EQ(AbbeelNgWorld(7).true_weights, a.true_weights);
  EXPECT_NE(AbbeelNgWorld(8).true_weights, a.true_weights);
  // about 10 % of the macro-cells are rewarded: over 200 seeds, 6.4 per world on average
  double nonzero = 0;
  for (uint64_t seed = 0; seed < 200; ++seed)
    nonzero += (AbbeelNgWorld(seed, 16, 2).true_weights.array() > 0).count();
  EXPECT_NEAR(nonzero / 200, 6.4, 0.6);
}

TEST(ToyNavigationWorld, ExpertAvoidsTheRocksAndReachesTheGoal) {
  const GridWorld w = ToyNavigationWorld();
  const auto mdp = BuildMdp(w);
  ASSERT_TRUE(mdp.ok()) << mdp.error().message;
  const auto vi = engine::SolveValueIteration(*mdp, engine::LinearReward(*mdp, w.true_weights));
  ASSERT_TRUE(vi.converged);
  Cell c = w.starts[0];
  for (int step = 0; step < 40 && !(c == *w.goal); ++step) {
    EXPECT_NE(w.terrains[w.TerrainAt(c)].name, "rocks") << "at " << c.x << "," << c.y;
    c = w.Move(c, vi.greedy.Action(w.StateOf(c)));
  }
  EXPECT_EQ(c, *w.goal);
}

TEST(GridWorld, ValidateExplainsWhatIsWrong) {
  GridWorld w;
  EXPECT_TRUE(w.Validate().ok());
  GridWorld bad = w;
  bad.num_actions = 3;
  EXPECT_FALSE(bad.Validate().ok());
  bad = w;
  bad.terrain_features = false;
  EXPECT_NE(bad.Validate().error().message.find("no features"), std::string::npos);
  bad = w;
  bad.goal = Cell{8, 0};
  EXPECT_FALSE(bad.Validate().ok());
  bad = w;
  bad.true_weights = Eigen::VectorXd::Ones(3);
  EXPECT_FALSE(bad.Validate().ok());
  bad = w;
  bad.terrain.assign(64, 2);
  EXPECT_FALSE(bad.Validate().ok());
}

TEST(GridWorld, TerminalGoalIsExcludedFromUniformStarts) {
  GridWorld w;
  w.width = w.height = 3;
  w.goal = Cell{2, 2};
  const auto mdp = BuildMdp(w);
  ASSERT_TRUE(mdp.ok());
  EXPECT_EQ(mdp->initial[w.StateOf(*w.goal)], 0.0);
  EXPECT_NEAR(mdp->initial.sum(), 1.0, 1e-15);
  EXPECT_TRUE(mdp->IsTerminal(8));
}

}  // namespace
}  // namespace apprentice::tasks::gridworld

namespace apprentice::tasks::gridworld {
namespace {

// Gridworld blocks take the solvers' noisy-target fast path; these check it against the generic
// computations (exact policy evaluation, and Q rebuilt by the unpadded backup).
engine::TabularMdp SlipperyWorldWithGoal() {
  GridWorld w;
  w.width = 24;
  w.height = 20;
  w.slip = 0.3;
  w.gamma = 0.97;
  w.terrains = {{"a", 0}, {"b", 0}, {"c", 0}};
  w.terrain.resize(w.NumCells());
  for (int s = 0; s < w.NumCells(); ++s) w.terrain[s] = static_cast<uint8_t>((s * 7 + s / 5) % 3);
  w.goal = Cell{20, 3};
  return BuildMdp(w).value();
}

TEST(GridWorldSolvers, FastPathMatchesExactPolicyEvaluation) {
  const engine::TabularMdp mdp = SlipperyWorldWithGoal();
  const engine::Reward r = engine::LinearReward(mdp, Eigen::Vector3d(-0.3, 0.2, -1.0));
  for (int threads : {1, 2}) {
    engine::ValueIterationOptions o;
    o.tolerance = 1e-11;
    o.threads = threads;
    const auto vi = engine::SolveValueIteration(mdp, r, o);
    ASSERT_TRUE(vi.converged);
    const auto exact = engine::EvaluatePolicy(mdp, r, vi.greedy);
    ASSERT_TRUE(exact.ok());
    EXPECT_LT((*exact - vi.values).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT(engine::BellmanResidual(mdp, r, vi.values), 1e-9);
  }
}

TEST(GridWorldSolvers, ThreadCountDoesNotChangeTheValues) {
  const engine::TabularMdp mdp = SlipperyWorldWithGoal();
  const engine::Reward r = engine::LinearReward(mdp, Eigen::Vector3d(0.5, -0.2, 0.1));
  engine::ValueIterationOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const auto a = engine::SolveValueIteration(mdp, r, one);
  const auto b = engine::SolveValueIteration(mdp, r, two);
  EXPECT_EQ(a.sweeps, b.sweeps);
  EXPECT_EQ(a.values, b.values);  // bit for bit
}

TEST(GridWorldSolvers, SoftFastPathIsASoftBellmanFixedPoint) {
  const engine::TabularMdp mdp = SlipperyWorldWithGoal();
  const engine::Reward r = engine::LinearReward(mdp, Eigen::Vector3d(-0.3, 0.2, -1.0));
  engine::ValueIterationOptions o;
  o.tolerance = 1e-11;
  const auto soft = engine::SolveSoftValueIteration(mdp, r, o);
  ASSERT_TRUE(soft.converged);
  // soft.q is rebuilt by the generic (unpadded) backup from the final values
  for (StateId s = 0; s < mdp.num_states(); ++s) {
    if (mdp.IsTerminal(s)) continue;
    const double lse = std::log(soft.q.row(s).array().exp().sum());
    ASSERT_NEAR(lse, soft.values[s], 1e-8) << "state " << s;
  }
}

}  // namespace
}  // namespace apprentice::tasks::gridworld

namespace apprentice::tasks::gridworld {
namespace {

TEST(GridWorldSolvers, SoftFastPathHandlesRewardsSpanningHundreds) {
  // values spanning more than the shared-exp range switch that sweep to per-state log-sum-exp
  const engine::TabularMdp mdp = SlipperyWorldWithGoal();
  for (double scale : {1.0, 40.0}) {
    const engine::Reward r = engine::LinearReward(mdp, scale * Eigen::Vector3d(-0.3, 0.2, -1.0));
    engine::ValueIterationOptions o;
    o.tolerance = 1e-10;
    const auto soft = engine::SolveSoftValueIteration(mdp, r, o);
    ASSERT_TRUE(soft.converged) << scale;
    ASSERT_TRUE(soft.values.allFinite());
    for (StateId s = 0; s < mdp.num_states(); ++s) {
      if (mdp.IsTerminal(s)) continue;
      const double m = soft.q.row(s).maxCoeff();
      const double lse = m + std::log((soft.q.row(s).array() - m).exp().sum());
      ASSERT_NEAR(lse, soft.values[s], 1e-7 * (1 + std::abs(lse))) << "state " << s << " scale " << scale;
    }
  }
}

}  // namespace
}  // namespace apprentice::tasks::gridworld
