// The learner registry: every learner builds from its declared defaults and steps once on a tiny
// world; bad values are rejected with a message naming the parameter; parsing and JSON round-trip.

#include "engine/learners/registry.h"

#include <gtest/gtest.h>

#include <set>

#include "engine/learners/explain.h"
#include "engine/learners/mmp.h"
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
std::unique_ptr<Tiny> MakeTiny(bool warm_start = true) {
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
  TabularPlannerOptions po;
  po.warm_start = warm_start;
  t->planner = std::make_unique<TabularPlanner>(t->mdp, po);
  return t;
}

TEST(Registry, DeclaresEveryLearnerWithDocumentedParameters) {
  std::set<std::string> ids;
  for (const LearnerInfo& info : Learners()) {
    SCOPED_TRACE(info.id);
    EXPECT_TRUE(ids.insert(info.id).second) << "duplicate id";
    EXPECT_FALSE(info.label.empty());
    EXPECT_FALSE(info.description.empty());
    // behavioural cloning is one fit: every other learner has an iteration budget
    if (info.id != "bc") {
      EXPECT_NE(info.Param("iterations"), nullptr);
    }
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
  EXPECT_EQ(ids, (std::set<std::string>{"max-margin", "projection", "mwal", "mmp", "maxent", "maxcausalent", "bc",
                                        "dagger", "hg-dagger", "ensemble-dagger", "safe-dagger", "thrifty-dagger"}));
  EXPECT_EQ(FindLearner("nope"), nullptr);
}

// Each iteration of projection, max-margin and MMP starts its planner from the previous
// iteration's policy, values and occupancy; a planner that solves every time from scratch gives
// the same run (weights, policies, μ) to round-off
TEST(Registry, WarmStartedPlannersGiveTheColdRun) {
  for (const char* id : {"projection", "max-margin", "mmp"}) {
    SCOPED_TRACE(id);
    const LearnerInfo& info = *FindLearner(id);
    auto warm_world = MakeTiny(true), cold_world = MakeTiny(false);
    auto warm = MakeLearner(info.id, DefaultParams(info), warm_world->Problem()).value();
    auto cold = MakeLearner(info.id, DefaultParams(info), cold_world->Problem()).value();
    size_t compared = 0;  // records whose weights are defined (max-margin's margin > 0)
    for (int i = 0; i < 6; ++i) {
      auto a = warm->Step({});
      auto b = cold->Step({});
      ASSERT_EQ(a.ok(), b.ok());
      if (!a.ok()) break;  // both converged or both failed at the same step
      // a zero margin leaves max-margin's w undetermined (any w of the degenerate QP): stop there
      if (info.id == "max-margin" && (*a)->objective < 1e-9) break;
      EXPECT_LT(((*a)->weights - (*b)->weights).cwiseAbs().maxCoeff(), 1e-9) << "iteration " << i;
      ++compared;
    }
    EXPECT_GE(compared, 3u);
    const LearnedResult lw = warm->Learned(), lc = cold->Learned();
    ASSERT_EQ(lw.policies.size(), lc.policies.size());
    for (size_t k = 0; k < std::min(compared, lw.policies.size()); ++k) {
      EXPECT_EQ(lw.policies[k]->Actions(), lc.policies[k]->Actions());
      if (k < lw.policy_mu.size()) EXPECT_LT((lw.policy_mu[k] - lc.policy_mu[k]).cwiseAbs().maxCoeff(), 1e-10);
    }
  }
}

// the inverse-RL learners on the tiny MDP; the imitation learners need an environment and are
// built and stepped in tests/engine/imitation/registry_entries_test.cpp
TEST(Registry, EveryLearnerBuildsFromItsDefaultsAndStepsOnce) {
  for (const LearnerInfo& info : Learners()) {
    SCOPED_TRACE(info.id);
    if (info.requirements.environment) {
      EXPECT_FALSE(MakeLearner(info.id, DefaultParams(info), MakeTiny()->Problem()).ok());  // no environment: refused
      continue;
    }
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

std::vector<std::string> IdsOf(const std::vector<LearnerInfo>& v) {
  std::vector<std::string> ids;
  for (const LearnerInfo& i : v) ids.push_back(i.id);
  return ids;
}

TEST(Registry, DefaultRegistryHasOneEntryPerLearnerInMenuOrder) {
  EXPECT_EQ(IdsOf(DefaultRegistry().All()),
            (std::vector<std::string>{"max-margin", "projection", "mwal", "mmp", "maxent", "maxcausalent", "bc", "dagger",
                                      "hg-dagger", "ensemble-dagger", "safe-dagger", "thrifty-dagger"}));
  EXPECT_EQ(&Learners(), &DefaultRegistry().All());  // the free functions are the default registry
  EXPECT_EQ(LearnerIds(), DefaultRegistry().Ids());
  EXPECT_EQ(DefaultRegistry().Preferred(), "projection");
  for (const LearnerInfo& info : Learners()) {
    SCOPED_TRACE(info.id);
    EXPECT_TRUE(static_cast<bool>(info.make));
    EXPECT_TRUE(static_cast<bool>(info.explain));
    EXPECT_TRUE(static_cast<bool>(info.caption));
  }
}

TEST(Registry, OfferedKeepsTheLearnersWhoseRequirementsATaskMeets) {
  const LearnerRegistry& r = DefaultRegistry();
  Capabilities none;  // a planner and nothing more: Abbeel & Ng only
  EXPECT_EQ(IdsOf(r.Offered(none)), (std::vector<std::string>{"max-margin", "projection"}));
  Capabilities mdp;
  mdp.has_mdp = true;  // no loss-augmented planning: no MMP
  EXPECT_EQ(IdsOf(r.Offered(mdp)), (std::vector<std::string>{"max-margin", "projection", "maxent", "maxcausalent"}));
  Capabilities costs;  // the parking lot: loss-augmented, no MDP (no MaxEnt), costs only (no MWAL)
  costs.loss_augmented = true;
  EXPECT_EQ(IdsOf(r.Offered(costs)), (std::vector<std::string>{"max-margin", "projection", "mmp"}));
  Capabilities environment;  // an environment and nothing more: the imitation learners (and Abbeel & Ng)
  environment.has_environment = true;
  EXPECT_EQ(IdsOf(r.Offered(environment)),
            (std::vector<std::string>{"max-margin", "projection", "bc", "dagger", "hg-dagger", "ensemble-dagger",
                                      "safe-dagger", "thrifty-dagger"}));
  Capabilities all;
  all.has_mdp = all.loss_augmented = all.features_more_is_better = true;
  EXPECT_EQ(IdsOf(r.Offered(all)).size(), r.All().size() - 6);  // all but the six that need an environment
  all.has_environment = true;
  EXPECT_EQ(IdsOf(r.Offered(all)), IdsOf(r.All()));
  EXPECT_TRUE(FindLearner("thrifty-dagger")->requirements.environment);
  EXPECT_TRUE(FindLearner("thrifty-dagger")->requirements.no_planner);
  EXPECT_TRUE(FindLearner("mwal")->requirements.features_more_is_better);
  EXPECT_TRUE(FindLearner("mmp")->requirements.loss_augmented);
  EXPECT_FALSE(FindLearner("mmp")->requirements.tabular_mdp);
  EXPECT_TRUE(FindLearner("maxcausalent")->requirements.tabular_mdp);
}

TEST(Registry, ATaskAdjustsItsCopyAndMakeDispatchesThroughTheEntry) {
  LearnerRegistry r = DefaultRegistry();
  ASSERT_TRUE(r.WithDefault("mmp", "rate", 1.0).ok());
  ASSERT_TRUE(r.Adjust("mmp", [](LearnerInfo& m) { m.description = "mine"; }).ok());
  ASSERT_TRUE(r.MoveToFront("projection").ok());
  EXPECT_FALSE(r.WithDefault("mmp", "nope", 1.0).ok());
  EXPECT_FALSE(r.Adjust("nope", [](LearnerInfo&) {}).ok());
  EXPECT_EQ(r.Find("mmp")->Param("rate")->default_value, 1.0);
  EXPECT_EQ(r.Find("mmp")->description, "mine");
  EXPECT_EQ(r.All().front().id, "projection");
  EXPECT_EQ(FindLearner("mmp")->Param("rate")->default_value, 0.1);  // the default registry is untouched
  // a learner registered under a new id is built by its own factory, not by its id
  int built = 0;
  LearnerInfo custom = *FindLearner("projection");
  custom.id = "custom";
  const LearnerFactory projection = custom.make;
  custom.make = [&built, projection](const LearnerInfo& info, const ParamValues& v, const LearningProblem& p) {
    ++built;
    EXPECT_EQ(v.at("iterations"), 30);  // the defaults are filled in
    return projection(info, v, p);
  };
  r.Register(custom);
  auto tiny = MakeTiny();
  auto learner = r.Make("custom", {}, tiny->Problem());
  ASSERT_TRUE(learner.ok()) << learner.error().message;
  EXPECT_EQ(built, 1);
  EXPECT_EQ(r.All().back().id, "custom");
  r.Register(custom);  // the same id again replaces it
  EXPECT_EQ(r.All().size(), DefaultRegistry().All().size() + 1);
  EXPECT_FALSE(MakeLearner("custom", {}, tiny->Problem()).ok());  // not in the default registry
  custom.make = nullptr;
  EXPECT_FALSE(MakeLearner(custom, {}, tiny->Problem()).ok());
}

// MMP through the registry: margin=off-path is Ratliff et al.'s per-cell loss (one unit off the
// demonstrated cells), and the run is the one built by hand with OffPathLoss; the default margin is
// the lecture's (DisagreementLoss, the tabular planner's MmpLoss)
TEST(Registry, MmpThroughTheRegistryEqualsMmpWithTheHandMadeCellLoss) {
  auto a = MakeTiny(), b = MakeTiny();
  ASSERT_NE(FindLearner("mmp")->Param("margin"), nullptr);
  EXPECT_EQ(FindLearner("mmp")->Param("margin")->default_value, 0.0);  // disagree
  auto via = MakeLearner("mmp", {{"iterations", 4}, {"margin", 1}}, a->Problem());
  ASSERT_TRUE(via.ok()) << via.error().message;
  MmpOptions o;
  o.rate = 0.1;
  o.regularization = 0.01;
  o.max_iterations = 4;
  auto direct = MmpLearner::Create({{b->planner.get(), b->mu_e, OffPathLoss(b->mdp.num_states(), b->demos), 1.0}}, o);
  ASSERT_TRUE(direct.ok()) << direct.error().message;
  for (int t = 0; t < 4; ++t) {
    SCOPED_TRACE(t);
    auto ra = (*via)->Step({});
    auto rb = (*direct)->Step({});
    ASSERT_TRUE(ra.ok() && rb.ok());
    EXPECT_EQ((*ra)->weights, (*rb)->weights);
    EXPECT_EQ((*ra)->mu, (*rb)->mu);
    EXPECT_EQ((*ra)->objective, (*rb)->objective);
    EXPECT_EQ((*ra)->extras, (*rb)->extras);
  }
  EXPECT_EQ((*via)->Learned().weights, (*direct)->Learned().weights);
  // the tabular planner's loss is the lecture's DisagreementLoss, scaled by the loss weight, and the
  // default run is MMP with it
  Result<LossAugmentation> loss = a->planner->MmpLoss(&a->demos, 2.0);
  ASSERT_TRUE(loss.ok());
  EXPECT_EQ(loss->loss, DisagreementLoss(a->mdp.num_states(), a->mdp.num_actions(), a->demos, 2.0));
  auto c = MakeTiny(), d = MakeTiny();
  auto by_default = MakeLearner("mmp", {{"iterations", 2}}, c->Problem());
  ASSERT_TRUE(by_default.ok()) << by_default.error().message;
  auto seed_loss = MmpLearner::Create(
      {{d->planner.get(), d->mu_e, DisagreementLoss(d->mdp.num_states(), d->mdp.num_actions(), d->demos), 1.0}}, o);
  ASSERT_TRUE(seed_loss.ok());
  for (int t = 0; t < 2; ++t) {
    auto ra = (*by_default)->Step({});
    auto rb = (*seed_loss)->Step({});
    ASSERT_TRUE(ra.ok() && rb.ok());
    EXPECT_EQ((*ra)->objective, (*rb)->objective);
    EXPECT_EQ((*ra)->weights, (*rb)->weights);
  }
  EXPECT_FALSE(static_cast<bool>(loss->projection));
  EXPECT_FALSE(a->planner->MmpLoss(nullptr, 1.0).ok());
}

// a planner with no loss-augmented planning of its own (Planner's default MmpLoss)
class PlainPlanner final : public Planner {
 public:
  explicit PlainPlanner(Planner& inner) : inner_(inner) {}
  const std::vector<std::string>& FeatureNames() const override { return inner_.FeatureNames(); }
  double Gamma() const override { return inner_.Gamma(); }
  bool Scaled() const override { return inner_.Scaled(); }
  Result<BestResponse> Solve(const Eigen::VectorXd& w, std::stop_token s) override { return inner_.Solve(w, s); }
  Result<BestResponse> SolveLossAugmented(const Eigen::VectorXd& w, const Eigen::VectorXd& l, std::stop_token s) override {
    return inner_.SolveLossAugmented(w, l, s);
  }
  Result<Eigen::VectorXd> Evaluate(const engine::Policy& p) override { return inner_.Evaluate(p); }
  engine::Policy RandomBehaviour(uint64_t seed) const override { return inner_.RandomBehaviour(seed); }

 private:
  Planner& inner_;
};

TEST(Registry, MmpNeedsAPlannerThatSuppliesItsLoss) {
  auto tiny = MakeTiny();
  PlainPlanner plain(*tiny->planner);
  LearningProblem p = tiny->Problem();
  p.planner = &plain;
  auto r = MakeLearner("mmp", {}, p);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("loss-augmented"), std::string::npos) << r.error().message;
  EXPECT_TRUE(MakeLearner("projection", {}, p).ok());
}

// Teach mode's words come from each learner's entry, with today's wording
TEST(Registry, EachLearnerExplainsAndCaptionsItsOwnIterations) {
  const std::vector<std::string> names{"a", "b"};
  const Eigen::VectorXd mu_e = Eigen::Vector2d(0.5, 0.5);
  IterationRecord r;
  r.iteration = 3;
  r.weights = Eigen::Vector2d(0.25, -0.5);
  r.mu = Eigen::Vector2d(0.4, 0.6);
  r.objective_name = "margin";
  r.objective = 0.042;
  r.extras = {{"c", 0.42}, {"mix_distance", 0.01}, {"beta", 0.7}, {"hinge", 0.2}, {"alpha", 0.05},
              {"grad_norm", 1.5}, {"step", 0.03}};
  auto explain = [&](const std::string& id) { return FindLearner(id)->explain(r, nullptr, names, mu_e); };
  auto caption = [&](const std::string& id) { return FindLearner(id)->caption(r, nullptr); };
  EXPECT_NE(explain("max-margin").find("Solved the max-margin QP: the weights w = (a +0.25, b -0.5) with ‖w‖ ≤ 1"),
            std::string::npos) << explain("max-margin");
  EXPECT_NE(explain("max-margin").find("Then the planner found the best policy under w: μ(3) = (a +0.4, b +0.6)."),
            std::string::npos);
  EXPECT_NE(explain("projection").find("Projected μ_E onto the line from μ̄(1) to μ(2): μ̄ moved a fraction c = 0.42"),
            std::string::npos) << explain("projection");
  EXPECT_NE(explain("projection").find("The best mixture of the policies so far is 0.01 from μ_E."), std::string::npos);
  EXPECT_NE(explain("mwal").find("Round 3: the feature weights w = (a +0.25, b -0.5) come from multiplicative updates."),
            std::string::npos) << explain("mwal");
  EXPECT_NE(explain("mwal").find("β^G (β = 0.7)"), std::string::npos);
  EXPECT_NE(explain("mmp").find("one unit of loss for every cell off the demonstrations"), std::string::npos);
  EXPECT_NE(explain("mmp").find("is 0.2. Took a subgradient step of size α = 0.05 (‖g‖ = 1.5)"), std::string::npos)
      << explain("mmp");
  EXPECT_NE(explain("maxent").find("Visitation pass under θ = (a +0.25, b -0.5): the backward pass"), std::string::npos);
  EXPECT_NE(explain("maxent").find("Took a step of length 0.03 along it."), std::string::npos);
  EXPECT_NE(explain("maxcausalent").find("Soft value iteration under θ"), std::string::npos);
  EXPECT_EQ(caption("max-margin"), "solved the QP for w; new policy π(3)");
  EXPECT_EQ(caption("projection"), "μ̄ moved toward μ_E (c = 0.42)");
  EXPECT_EQ(caption("mwal"), "multiplicative weight update (β = 0.7)");
  EXPECT_EQ(caption("mmp"), "loss-augmented plan, subgradient step α = 0.05");
  EXPECT_EQ(caption("maxent"), "visitation pass, gradient μ_E − E[φ]");
  EXPECT_EQ(caption("maxcausalent"), "soft value iteration, gradient μ_E − E[φ]");
  // Abbeel & Ng's iteration 0 is the random π(0), and their stopping iteration plans nothing
  r.iteration = 0;
  EXPECT_EQ(caption("projection"), "random policy π(0) and its μ(0)");
  EXPECT_NE(explain("max-margin").find("Iteration 0: drew a random policy π(0)"), std::string::npos);
  r.iteration = 2;
  r.converged = true;
  EXPECT_NE(explain("projection").find("t ≤ ε, so the learner stops: no policy is planned."), std::string::npos);
  // the per-learner facts the workbench reads instead of ids
  EXPECT_TRUE(FindLearner("max-margin")->random_first_iteration);
  EXPECT_FALSE(FindLearner("mwal")->random_first_iteration);
  EXPECT_TRUE(FindLearner("mwal")->policy_per_iteration);
  EXPECT_FALSE(FindLearner("mmp")->policy_per_iteration);
  EXPECT_EQ(FindLearner("projection")->step, FeatureSpaceStep::kMuBarArrow);
  EXPECT_EQ(FindLearner("maxent")->step, FeatureSpaceStep::kNone);
  EXPECT_EQ(FindLearner("mmp")->step, FeatureSpaceStep::kNewMu);
  EXPECT_NE(GenericExplanation(r, names, mu_e).find("Iteration 2: margin = 0.042"), std::string::npos);
}

}  // namespace
}  // namespace apprentice::learners
