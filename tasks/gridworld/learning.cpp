#include "tasks/gridworld/learning.h"

#include <cstdio>

#include "engine/trajectory.h"
#include "engine/learners/tabular_planner.h"

namespace apprentice::tasks::gridworld {

namespace ln = learners;
using learners::LearnedPath;
using learners::LearnerRun;

namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

bool FeaturesMoreIsBetter(const GridWorld& world) {
  if (world.true_weights.size() == world.NumFeatures() && world.NumFeatures() > 0)
    return world.true_weights.minCoeff() >= 0.0;
  return !world.terrain_features;
}

ln::Capabilities GridworldCapabilities(const GridWorld& world) {
  ln::Capabilities c;
  c.has_mdp = true;
  c.loss_augmented = true;
  c.features_more_is_better = FeaturesMoreIsBetter(world);
  c.has_environment = true;  // GridworldTask::MakeEnvironment / MakeExpert (tasks/gridworld/environment.h)
  return c;
}

Result<std::unique_ptr<LearnerRun>> BuildGridworldRun(const Document& doc,
                                                      std::shared_ptr<const engine::TabularMdp> mdp,
                                                      const std::string& id, const ln::ParamValues& params,
                                                      uint64_t document_version) {
  const ln::LearnerInfo* info = ln::FindLearner(id);
  if (!info) return Error{"unknown learner \"" + id + "\" (" + ln::LearnerIds() + ")"};
  if (Status s = ln::CheckParams(*info, params); !s) return s.error();
  if (!mdp) return Error{"the world has no valid MDP, so there is nothing to learn in"};
  const auto& demos = doc.demos.trajectories;
  if (demos.empty())
    return Error{"no demonstrations to learn from: lay one with the Demonstrate tool (Demos tab) or add an expert demonstration"};
  for (size_t k = 0; k < demos.size(); ++k)
    if (demos[k].states.empty())
      return Error{"demonstration " + std::to_string(k + 1) + " is empty: delete it (Demos tab) before learning"};
  if (mdp->num_features() == 0) return Error{"the world has no features to learn weights for"};
  if (info->requirements.features_more_is_better && !FeaturesMoreIsBetter(doc.world))
    return Error{info->label + " assumes features where more is better (rewards w >= 0); this world's "
                 "terrain features include costs, so it is not offered here"};
  engine::EmpiricalOptions eo;
  eo.gamma = mdp->gamma;
  eo.scale = true;
  Result<engine::FeatureExpectationEstimate> estimate = engine::EmpiricalFeatureExpectations(*mdp, demos, eo);
  if (!estimate) return Error{"the demonstrations do not fit the world: " + estimate.error().message};
  auto run = std::make_unique<LearnerRun>();
  run->learner_id = id;
  run->params = params;
  run->feature_names = mdp->feature_names;
  run->mu_expert = estimate->mu;
  run->scaled = true;
  if (doc.world.true_weights.size() == mdp->num_features()) run->true_weights = doc.world.true_weights;
  const ln::ParamSpec* it = info->Param("iterations");
  auto found = params.find("iterations");
  run->budget = static_cast<int>(found != params.end() ? found->second : it ? it->default_value : 0);
  run->document_version = document_version;
  run->mdp = std::move(mdp);
  run->demonstrations = demos;
  run->task_data = std::make_shared<const GridWorld>(doc.world);
  run->planner = std::make_unique<ln::TabularPlanner>(*run->mdp);
  return run;
}

LearnedPath ComputeLearnedPath(const GridWorld& world, const ln::LearnedResult& learned) {
  LearnedPath path;
  const int n = static_cast<int>(learned.policies.size());
  if (n == 0) {
    path.policy = "no policy yet";
    return path;
  }
  int k = 0;
  if (n == 1) {
    path.policy = "its policy";
  } else if (learned.closest_single >= 0 && learned.closest_single < n) {
    k = learned.closest_single;
    path.policy = "π(" + std::to_string(k) + ")" + ", closest to μ_E";
  } else if (learned.lambda.size() == n) {
    learned.lambda.maxCoeff(&k);
    path.policy = "π(" + std::to_string(k) + ")" + ", largest λ " + Num(learned.lambda[k]);
  } else {
    k = n - 1;
    path.policy = "π(" + std::to_string(k) + ")" + ", the last";
  }
  return PolicyPath(world, learned.policies[static_cast<size_t>(k)].get(), k, std::move(path.policy));
}

LearnedPath PolicyPath(const GridWorld& world, const engine::Policy* policy, int index, std::string label) {
  LearnedPath path;
  path.policy_index = index;
  path.policy = std::move(label);
  if (!policy || policy->num_states() != world.NumCells()) return path;
  engine::Policy most_likely;
  if (!policy->IsDeterministic()) {
    // a stochastic policy (MaxEnt's soft-max): its most likely action in every state
    std::vector<engine::ActionId> actions(static_cast<size_t>(policy->num_states()));
    for (int s = 0; s < policy->num_states(); ++s) actions[static_cast<size_t>(s)] = policy->MostLikely(s);
    most_likely = engine::Policy::Deterministic(std::move(actions), policy->num_actions());
    policy = &most_likely;
    path.policy = path.policy == "its policy" ? "most likely actions" : path.policy + ", most likely actions";
  }
  const Cell start = DefaultStart(world);
  path.states = GreedyPath(world, *policy, start, 2 * (world.width + world.height)).states;
  path.reaches_goal = !path.states.empty() && world.goal && world.goal_terminal &&
                      world.CellOf(path.states.back()) == *world.goal;
  return path;
}

}  // namespace apprentice::tasks::gridworld
