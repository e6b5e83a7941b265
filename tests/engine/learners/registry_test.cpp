// The learner registry: every learner builds from its declared defaults and steps once on a tiny
// world; bad values are rejected with a message naming the parameter; parsing and JSON round-trip.

#include "engine/learners/registry.h"

#include <gtest/gtest.h>

#include <set>

#include "engine/learners/tabular_planner.h"
#include "engine/trajectory.h"
#include "tasks/gridworld/gridworld.h"

namespace apprentice::learners {
namespace {

namespace gw = tasks::gridworld;

struct Tiny {
  engine::TabularMdp mdp;
  std::vector<engine::Trajectory> demos;
  Eigen::VectorXd mu_e;
  std::unique_ptr<TabularPlanner> planner;
  LearningProblem Problem() {
    LearningProblem p;
    p.planner = planner.get();
    p.mu_expert = mu_e;
    p.demonstrations = &demos;
    p.mdp = &mdp;
    return p;
  }
};

// the lecture toy world and one demonstration along the path at the bottom (it avoids the rocks)
std::unique_ptr<Tiny> MakeTiny() {
  auto t = std::make_unique<Tiny>();
  const gw::GridWorld world = gw::ToyNavigationWorld();
  t->mdp = gw::BuildMdp(world).value();
  engine::Trajectory d;
  gw::Cell c{0, 3};
  d.states.push_back(world.StateOf(c));
  auto go = [&](int action, int n) {
    for (int i = 0; i < n; ++i) {
      c = world.Move(c, action);
      d.actions.push_back(action);
      d.states.push_back(world.StateOf(c));
    }
  };
  go(3, 3);  // south to (0, 0)
  go(0, 9);  // east to (9, 0)
  go(1, 6);  // north to the goal (9, 6)
  t->demos = {d};
  engine::EmpiricalOptions eo;
  eo.gamma = t->mdp.gamma;
  eo.scale = true;
  t->mu_e = engine::EmpiricalFeatureExpectations(t->mdp, t->demos, eo).value().mu;
  t->planner = std::make_unique<TabularPlanner>(t->mdp);
  return t;
}

TEST(Registry, DeclaresEveryLearnerWithDocumentedParameters) {
  std::set<std::string> ids;
  for (const LearnerInfo& info : Learners()) {
    SCOPED_TRACE(info.id);
    EXPECT_TRUE(ids.insert(info.id).second) << "duplicate id";
    EXPECT_FALSE(info.label.empty());
    EXPECT_FALSE(info.description.empty());
    EXPECT_NE(info.Param("iterations"), nullptr);
    for (const ParamSpec& p : info.params) {
      SCOPED_TRACE(p.name);
      EXPECT_FALSE(p.tooltip.empty());
      EXPECT_FALSE(p.label.empty());
      EXPECT_LE(p.min, p.default_value);
      EXPECT_GE(p.max, p.default_value);
      if (p.kind == ParamKind::kChoice) {
        EXPECT_EQ(p.max + 1, static_cast<double>(p.choices.size()));
      }
      if (p.log_scale) {
        EXPECT_GT(p.min, 0.0);
      }
    }
  }
  EXPECT_EQ(ids, (std::set<std::string>{"max-margin", "projection", "mwal", "mmp", "maxent", "maxcausalent"}));
  EXPECT_EQ(FindLearner("nope"), nullptr);
}

TEST(Registry, EveryLearnerBuildsFromItsDefaultsAndStepsOnce) {
  for (const LearnerInfo& info : Learners()) {
    SCOPED_TRACE(info.id);
    auto tiny = MakeTiny();  // a fresh planner per learner (it keeps warm-start state)
    Result<std::unique_ptr<Learner>> learner = MakeLearner(info.id, DefaultParams(info), tiny->Problem());
    ASSERT_TRUE(learner.ok()) << learner.error().message;
    EXPECT_EQ((*learner)->Name(), info.id);
    auto record = (*learner)->Step({});
    ASSERT_TRUE(record.ok()) << record.error().message;
    EXPECT_EQ((*learner)->History().size(), 1u);
    EXPECT_EQ((*record)->weights.size(), tiny->mdp.num_features());
    EXPECT_TRUE(std::isfinite((*record)->objective));
  }
}

TEST(Registry, MissingValuesTakeTheirDefaultsAndChangeTheLearner) {
  auto tiny = MakeTiny();
  // a budget of 2 RL calls: π(0) plus two iterations, then Done
  auto learner = MakeLearner("projection", {{"iterations", 2}, {"epsilon", 1e-12}}, tiny->Problem());
  ASSERT_TRUE(learner.ok()) << learner.error().message;
  int steps = 0;
  while (!(*learner)->Done() && steps < 10) {
    ASSERT_TRUE((*learner)->Step({}).ok());
    ++steps;
  }
  EXPECT_EQ(steps, 3);
}

TEST(Registry, BadValuesAreRejectedWithTheParameterNamed) {
  auto tiny = MakeTiny();
  auto r = MakeLearner("projection", {{"epsilon", -1.0}}, tiny->Problem());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("\"epsilon\""), std::string::npos) << r.error().message;
  r = MakeLearner("maxent", {{"iterations", 2.5}}, tiny->Problem());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("\"iterations\""), std::string::npos) << r.error().message;
  r = MakeLearner("mwal", {{"rate", 0.1}}, tiny->Problem());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("\"rate\""), std::string::npos) << r.error().message;
  r = MakeLearner("maxent", {{"optimizer", 7}}, tiny->Problem());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("\"optimizer\""), std::string::npos) << r.error().message;
  r = MakeLearner("nope", {}, tiny->Problem());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("max-margin"), std::string::npos) << r.error().message;
  // a learner that needs the tabular MDP says so when the task has none
  LearningProblem no_mdp = tiny->Problem();
  no_mdp.mdp = nullptr;
  r = MakeLearner("maxent", {}, no_mdp);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("tabular"), std::string::npos) << r.error().message;
  EXPECT_TRUE(MakeLearner("projection", {}, no_mdp).ok());  // Abbeel & Ng need only the planner
}

TEST(Registry, ParsesAndFormatsEveryKind) {
  const LearnerInfo& maxent = *FindLearner("maxent");
  const ParamSpec& opt = *maxent.Param("optimizer");
  EXPECT_EQ(ParseParam(opt, "gradient").value(), 1.0);
  EXPECT_EQ(FormatParam(opt, 1.0), "gradient");
  auto bad = ParseParam(opt, "sgd");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("adam, gradient"), std::string::npos);
  const ParamSpec& term = *maxent.Param("require_terminal");
  EXPECT_EQ(ParseParam(term, "on").value(), 1.0);
  EXPECT_FALSE(ParseParam(term, "maybe").ok());
  EXPECT_EQ(ParseParam(*maxent.Param("rate"), "0.25").value(), 0.25);
  EXPECT_FALSE(ParseParam(*maxent.Param("rate"), "0.25x").ok());
  const engine::Json j = ParamsJson(maxent, {{"require_terminal", 1.0}});
  EXPECT_EQ(j["require_terminal"], true);
  EXPECT_EQ(j["optimizer"], "adam");
  EXPECT_EQ(j["iterations"], 30);
}

TEST(Registry, RequireTerminalReachesMaxEnt) {
  // the toy demonstration ends at the terminal goal, so both forms build; with require_terminal
  // only goal-reaching paths count, which changes the expected features of the first pass
  auto a = MakeTiny(), b = MakeTiny();
  auto free_paths = MakeLearner("maxent", {}, a->Problem());
  auto goal_paths = MakeLearner("maxent", {{"require_terminal", 1.0}}, b->Problem());
  ASSERT_TRUE(free_paths.ok() && goal_paths.ok());
  auto ra = (*free_paths)->Step({});
  auto rb = (*goal_paths)->Step({});
  ASSERT_TRUE(ra.ok() && rb.ok());
  EXPECT_GT(((*ra)->mu - (*rb)->mu).norm(), 1e-6);
}

}  // namespace
}  // namespace apprentice::learners
