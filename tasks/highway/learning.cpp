#include "tasks/highway/learning.h"

#include <chrono>

#include "tasks/highway/planner.h"
#include "engine/rng.h"
#include "tasks/highway/mdp.h"

namespace apprentice::tasks::highway {

namespace ln = learners;

ln::Capabilities HighwayCapabilities() {
  ln::Capabilities c;
  // the discretised MDP (mdp.h) and the demonstrations as its state sequences (TrajectoryOf):
  // MaxEnt and MaxCausalEnt (docs/highway.md, "The RL step")
  c.has_mdp = true;
  c.loss_augmented = true;
  c.features_more_is_better = false;
  c.has_environment = true;  // HighwayTask::MakeEnvironment / MakeExpert (environment.h)
  return c;
}

const ln::LearnerRegistry& HighwayRegistry() {
  static const ln::LearnerRegistry registry = [] {
    ln::LearnerRegistry r = ln::DefaultRegistry();
    // MaxEnt (2008) keeps one soft policy per step of its paths (T·29,376·5 doubles): paths of
    // the demonstrations' 1,200 steps would take 1.4 GB and ~T backward steps per iteration, so
    // the highway's paths are 1/(1−γ) = 100 steps (10 s), the horizon its discounting looks at
    (void)r.WithDefault("maxent", "horizon", kMaxEntHorizon);
    return r;
  }();
  return registry;
}

std::vector<ln::LearnerInfo> HighwayLearners() { return HighwayRegistry().Offered(HighwayCapabilities()); }

Result<ln::BuiltRun> BuildHighwayRun(const Road& road, const std::vector<Demonstration>& demos,
                                     std::shared_ptr<const engine::TabularMdp> mdp, const ln::LearnerInfo& info,
                                     const ln::ParamValues& params, uint64_t document_version) {
  if (Status s = ln::CheckParams(info, params); !s) return s.error();
  if (!mdp) return Error{"the road's traffic settings give no MDP, so there is nothing to learn in"};
  if (demos.empty())
    return Error{"no demonstrations to learn from: drive one with the arrow keys (Drive tab) or add a style's demonstration"};
  auto run = std::make_unique<ln::LearnerRun>();
  run->learner_id = info.id;
  run->params = params;
  run->feature_names = FeatureNames();
  run->mu_expert = EmpiricalMu(demos);
  run->scaled = true;
  const ln::ParamSpec* it = info.Param("iterations");
  auto found = params.find("iterations");
  run->budget = static_cast<int>(found != params.end() ? found->second : it ? it->default_value : 0);
  run->document_version = document_version;
  for (const Demonstration& d : demos) run->demonstrations.push_back(TrajectoryOf(d));
  run->mdp = std::move(mdp);
  run->task_data = std::make_shared<const HighwayRunData>(HighwayRunData{road, demos});
  run->planner = std::make_unique<HighwayPlanner>(*run->mdp);
  Result<std::unique_ptr<ln::Learner>> learner = ln::BuildRegistryLearner(*run, info);
  if (!learner) return learner.error();
  return ln::BuiltRun{std::move(run), std::move(*learner)};
}

SimulatedDriver SimulatePolicy(const engine::Policy& policy, const TrafficSettings& traffic, uint64_t seed, int steps) {
  SimulatedDriver out;
  out.mu = Eigen::VectorXd::Zero(kNumFeatures);
  Simulator sim(traffic, seed);
  engine::Rng rng(seed ^ 0x9e3779b97f4a7c15ull);
  double g = 1.0;
  for (int t = 0; t < steps; ++t) {
    const DiscreteState s = sim.Discretise();
    const int index = StateIndex(s);
    const auto [lane, distance] = ActiveFeatures(s);
    out.mu[lane] += g;
    if (distance >= 0) out.mu[distance] += g;
    out.lane_share[static_cast<size_t>(lane)] += 1.0 / steps;
    g *= kGamma;
    const int a = policy.IsDeterministic() ? policy.Action(index) : policy.Sample(index, rng);
    out.states.push_back(s);
    out.actions.push_back(a);
    sim.Step(a);
  }
  out.mu *= 1.0 - kGamma;
  out.collisions = sim.collisions();
  return out;
}

Result<TableRow> TableRowFor(const std::string& style, const Road& road, const std::vector<Demonstration>& demos,
                             std::shared_ptr<const engine::TabularMdp> mdp, const std::string& learner, int iterations) {
  const ln::LearnerInfo* info = HighwayRegistry().Find(learner);
  if (!info) return Error{"unknown learner \"" + learner + "\" (" + HighwayRegistry().Ids() + ")"};
  ln::ParamValues params = ln::DefaultParams(*info);
  if (info->Param("iterations")) params["iterations"] = iterations;
  if (info->Param("epsilon")) params["epsilon"] = 1e-15;  // run the whole budget, as the paper's 30 iterations
  Result<ln::BuiltRun> built = BuildHighwayRun(road, demos, mdp, *info, params, 0);
  if (!built) return built.error();
  const auto t0 = std::chrono::steady_clock::now();
  TableRow row;
  if (Status s = ln::RunToCompletion(*built->learner, std::stop_token{}); !s) {
    // a failed iteration (the engine's min-norm point can fail on near-duplicate μ): keep the
    // records so far, say so
    if (built->learner->History().size() < 2) return s.error();
    row.stopped = s.error().message;
  }
  row.style = style;
  row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  row.iterations = static_cast<int>(built->learner->History().size());
  row.mu_expert = built->run->mu_expert;
  const ln::LearnedResult learned = built->learner->Learned();
  if (learned.policies.empty()) return Error{learner + " found no policy"};
  row.chosen = learned.closest_single >= 0 ? learned.closest_single : static_cast<int>(learned.policies.size()) - 1;
  const engine::Policy& policy = *learned.policies[static_cast<size_t>(row.chosen)];
  // w̃: the weights of the iteration that planned π̃ (record k planned policy k for Abbeel & Ng)
  const auto& history = built->learner->History();
  row.weights = info->policy_per_iteration && row.chosen < static_cast<int>(history.size())
                    ? history[static_cast<size_t>(row.chosen)]->weights
                    : learned.weights;
  if (row.weights.norm() > 0) row.weights /= row.weights.norm();  // Table 1's w̃: ‖w̃‖₂ = 1
  row.mu_learned_mdp = static_cast<size_t>(row.chosen) < learned.policy_mu.size()
                           ? learned.policy_mu[static_cast<size_t>(row.chosen)]
                           : Eigen::VectorXd(*built->run->planner->Evaluate(policy));
  row.distance = (row.mu_expert - row.mu_learned_mdp).norm();
  const Demonstration& demo = demos.front();
  const int steps = static_cast<int>(demo.actions.size());
  const SimulatedDriver same = SimulatePolicy(policy, demo.traffic, demo.seed, steps);
  const SimulatedDriver unseen = SimulatePolicy(policy, road.traffic, road.test_seed, steps);
  row.mu_learned = same.mu;
  row.mu_unseen = unseen.mu;
  row.learned_collisions = same.collisions;
  row.unseen_collisions = unseen.collisions;
  row.demo_collisions = Drive(demo).collisions;
  return row;
}

}  // namespace apprentice::tasks::highway
