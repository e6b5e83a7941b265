// Learning on the highway: learned drivers reproduce their style when simulated in the continuous
// simulator (and the random initial policy π(0) of the same runs does not), the planner's
// Evaluate agrees with a Monte Carlo estimate in the MDP, and the expert of a style's weights
// drives that style.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/numeric.h"
#include "engine/solvers.h"
#include "engine/trajectory.h"
#include "engine/visitation.h"
#include "tasks/highway/drivers.h"
#include "tasks/highway/environment.h"
#include "tasks/highway/learning.h"
#include "tasks/highway/mdp.h"
#include "tasks/highway/planner.h"
#include "tasks/highway/session.h"
#include "tasks/task.h"

namespace apprentice::tasks::highway {
namespace {

namespace ln = learners;

const Road& TrainingRoad() {
  static const Road road = *LoadRoad(AssetPath("highway/training.json"));
  return road;
}

std::shared_ptr<const engine::TabularMdp> SharedMdp() {
  static const std::shared_ptr<const engine::TabularMdp> mdp =
      std::make_shared<const engine::TabularMdp>(*BuildHighwayMdp(TrainingRoad().traffic));
  return mdp;
}

struct Learned {
  SimulatedDriver driver;   // π̃ (closest to μ̂_E), simulated in the demonstration's traffic
  SimulatedDriver initial;  // the run's random π(0), the same way
};

Learned LearnStyle(const std::string& style, int iterations) {
  const Demonstration demo = *RecordStyle(style, TrainingRoad());
  const ln::LearnerInfo& info = *ln::FindLearner("projection");
  ln::ParamValues params = ln::DefaultParams(info);
  params["iterations"] = iterations;
  Result<ln::BuiltRun> built = BuildHighwayRun(TrainingRoad(), {demo}, SharedMdp(), info, params, 1);
  EXPECT_TRUE(built) << built.error().message;
  EXPECT_TRUE(ln::RunToCompletion(*built->learner, {}));
  const ln::LearnedResult learned = built->learner->Learned();
  EXPECT_GE(learned.closest_single, 0);
  const int steps = static_cast<int>(demo.actions.size());
  return {SimulatePolicy(*learned.policies[static_cast<size_t>(learned.closest_single)], demo.traffic, demo.seed, steps),
          SimulatePolicy(*learned.policies.front(), demo.traffic, demo.seed, steps)};
}

// nice collides far less than nasty, and the middle-lane driver keeps to the middle lane
bool StylesReproduced(const SimulatedDriver& nice, const SimulatedDriver& nasty, const SimulatedDriver& middle) {
  return 5 * nice.collisions < nasty.collisions && 10 * nice.mu[kCollisionFeature] < nasty.mu[kCollisionFeature] &&
         middle.lane_share[2] > 0.95;
}

TEST(HighwayLearning, LearnedDriversReproduceTheirStyleAndTheInitialPolicyDoesNot) {
  const Learned nice = LearnStyle("nice", 10), nasty = LearnStyle("nasty", 10), middle = LearnStyle("middle-lane", 10);
  EXPECT_TRUE(StylesReproduced(nice.driver, nasty.driver, middle.driver))
      << "collisions nice " << nice.driver.collisions << ", nasty " << nasty.driver.collisions << "; middle lane share "
      << middle.driver.lane_share[2];
  EXPECT_FALSE(StylesReproduced(nice.initial, nasty.initial, middle.initial))
      << "the random initial policies already pass: the check has no teeth";
}

// MaxEnt and MaxCausalEnt, offered through the task's registry (HighwayLearners), learn from the
// nasty demonstration a positive weight on the collision and a policy whose collision feature
// moves from the zero weights' (the first record) toward μ̂_E; the nice one a negative weight
struct SoftLearned {
  Eigen::VectorXd first_weights, weights, first_mu, mu, mu_expert;
};
SoftLearned LearnSoft(const std::string& id, const std::string& style, int iterations) {
  const Demonstration demo = *RecordStyle(style, TrainingRoad());
  const std::vector<ln::LearnerInfo> offered = HighwayLearners();
  const auto info = std::find_if(offered.begin(), offered.end(), [&](const ln::LearnerInfo& l) { return l.id == id; });
  EXPECT_NE(info, offered.end()) << id << " is not offered on the highway";
  if (info == offered.end()) return {};
  ln::ParamValues params = ln::DefaultParams(*info);
  params["iterations"] = iterations;
  params["rate"] = 0.2;
  Result<ln::BuiltRun> built = BuildHighwayRun(TrainingRoad(), {demo}, SharedMdp(), *info, params, 1);
  EXPECT_TRUE(built) << built.error().message;
  if (!built) return {};
  EXPECT_TRUE(ln::RunToCompletion(*built->learner, {}));
  const auto& history = built->learner->History();
  EXPECT_EQ(static_cast<int>(history.size()), iterations);
  return {history.front()->weights, history.back()->weights, history.front()->mu, history.back()->mu,
          built->run->mu_expert};
}

TEST(HighwayLearning, MaxEntAndMaxCausalEntLearnTheCollisionWeightOfAStyle) {
  // MaxEnt (2008) costs ~1.5 s per iteration here (paths of 100 steps): two records, the second
  // after one gradient step
  for (const auto& [id, iterations] : {std::pair<std::string, int>{"maxcausalent", 4}, {"maxent", 2}}) {
    const SoftLearned nasty = LearnSoft(id, "nasty", iterations);
    ASSERT_EQ(nasty.weights.size(), kNumFeatures) << id;
    EXPECT_EQ(nasty.first_weights.norm(), 0.0) << id << " starts from zero weights";
    EXPECT_GT(nasty.weights[kCollisionFeature], 0.1) << id << ": " << nasty.weights.transpose();
    // above every "car −k" behind it (a nasty driver does not linger behind cars)
    EXPECT_GT(nasty.weights[kCollisionFeature], nasty.weights.segment(kFirstDistanceFeature, 7).maxCoeff())
        << id << ": " << nasty.weights.transpose();
    if (id != "maxcausalent") continue;
    const double c = nasty.mu_expert[kCollisionFeature];
    EXPECT_LT(std::abs(nasty.mu[kCollisionFeature] - c), std::abs(nasty.first_mu[kCollisionFeature] - c) - 0.02)
        << id << ": μ_collision " << nasty.first_mu[kCollisionFeature] << " → " << nasty.mu[kCollisionFeature]
        << ", μ̂_E " << c;
  }
  const SoftLearned nice = LearnSoft("maxcausalent", "nice", 3);
  ASSERT_EQ(nice.weights.size(), kNumFeatures);
  EXPECT_LT(nice.weights[kCollisionFeature], -0.1) << nice.weights.transpose();
  EXPECT_GT(nice.weights[3], nice.weights[1]) << "nice prefers the right lane to the left: " << nice.weights.transpose();
}

// The planner's policy iteration (BiCGSTAB with the symmetric Gauss–Seidel preconditioner,
// linear_solve.cpp) against an independent solver: the engine's modified policy iteration with
// BiCGSTAB and the diagonal preconditioner on its own matrix, value iteration's stopping rule at
// 1e-11 (values within 1e-9 of V*), started from the planner's policy, its greedy pick redone with
// the planner's tie band 1e-10·(1 + ‖V‖∞). Same policy, the same values and μ within 1e-9.
TEST(HighwayLearning, PlannerSolveEqualsModifiedPolicyIteration) {
  const engine::TabularMdp& mdp = *SharedMdp();
  const Eigen::VectorXd w = StyleWeights("nice");
  HighwayPlanner planner(mdp);
  const ln::BestResponse best = planner.Solve(w, {}).value();
  engine::ModifiedPolicyIterationOptions o;
  o.evaluation = engine::PolicyEvaluation::kIterative;
  o.tolerance = 1e-11;
  o.initial_policy.resize(static_cast<size_t>(mdp.num_states()));
  for (int s = 0; s < mdp.num_states(); ++s) o.initial_policy[static_cast<size_t>(s)] = best.policy->Action(s);
  const engine::Reward r = engine::LinearReward(mdp, w / w.norm());  // the planner normalises w
  const engine::ModifiedPolicyIterationResult ref = engine::SolveModifiedPolicyIteration(mdp, r, o);
  ASSERT_TRUE(ref.converged);
  const double tie = 1e-10 * (1.0 + ref.values.cwiseAbs().maxCoeff());
  std::vector<engine::ActionId> actions(static_cast<size_t>(mdp.num_states()));
  int differ = 0;
  for (int s = 0; s < mdp.num_states(); ++s) {
    actions[static_cast<size_t>(s)] = engine::TieBrokenArgmax(ref.q.row(s), tie);
    differ += actions[static_cast<size_t>(s)] != best.policy->Action(s);
  }
  EXPECT_EQ(differ, 0);
  const engine::Policy greedy = engine::Policy::Deterministic(std::move(actions), mdp.num_actions());
  // V(start) = w·μ/(1−γ) unscaled; the planner reports it scaled by (1−γ) and w un-normalised
  EXPECT_NEAR(best.value, mdp.initial.dot(ref.values) * (1.0 - kGamma) * w.norm(), 1e-9 * w.norm());
  // μ from the occupancy's fixed-point iteration d ← D + γP_πᵀd (L1 error ≤ γ·1e-12/(1−γ))
  engine::VisitationOptions vo;
  vo.method = engine::VisitationMethod::kIterative;
  const Eigen::VectorXd mu_ref = engine::FeatureExpectations(mdp, greedy, vo).value() * (1.0 - kGamma);
  EXPECT_LT((best.mu - mu_ref).lpNorm<Eigen::Infinity>(), 1e-9);
}

TEST(HighwayLearning, PlannerEvaluateAgreesWithMonteCarloRolloutsInTheMdp) {
  HighwayPlanner planner(*SharedMdp());
  const engine::Policy random = planner.RandomBehaviour(3);
  Result<Eigen::VectorXd> exact = planner.Evaluate(random);
  ASSERT_TRUE(exact) << exact.error().message;
  EXPECT_NEAR(exact->head(kNumLanes).sum(), 1.0, 1e-9);  // one lane indicator per state, scaled
  const Eigen::VectorXd mc = engine::MonteCarloFeatureExpectations(*SharedMdp(), random, 400, 900, 5) * (1.0 - kGamma);
  EXPECT_LT((*exact - mc).cwiseAbs().maxCoeff(), 0.03) << exact->transpose() << "\n" << mc.transpose();
}

TEST(HighwayLearning, TheExpertOfAStylesWeightsDrivesThatStyle) {
  auto nice = HighwayExpert::Make(*SharedMdp(), StyleWeights("nice"));
  auto nasty = HighwayExpert::Make(*SharedMdp(), StyleWeights("nasty"));
  ASSERT_TRUE(nice && nasty);
  int hits[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    HighwayEnvironment env(TrainingRoad().traffic, 1200);
    env.Reset(9);
    HighwayExpert& expert = k == 0 ? **nice : **nasty;
    for (int t = 0; t < env.MaxSteps(); ++t) {
      Result<imitation::Action> a = expert.Act(env);
      ASSERT_TRUE(a);
      hits[k] += env.Step(*a).collision;
    }
  }
  EXPECT_LT(5 * hits[0], hits[1]) << "nice " << hits[0] << ", nasty " << hits[1];
}

}  // namespace
}  // namespace apprentice::tasks::highway
