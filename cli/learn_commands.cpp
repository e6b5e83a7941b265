#include "cli/learn_commands.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "engine/json_io.h"
#include "engine/learners/abbeel_ng.h"
#include "engine/learners/maxent.h"
#include "engine/learners/mmp.h"
#include "engine/learners/mwal.h"
#include "engine/learners/results_io.h"
#include "engine/learners/tabular_planner.h"
#include "engine/solvers.h"
#include "engine/trajectory.h"
#include "engine/visitation.h"
#include "tasks/gridworld/gridworld.h"

namespace apprentice::cli {
namespace {

using engine::Json;
namespace gw = tasks::gridworld;
namespace ln = learners;

Json VectorJson(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

std::string Hex(uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

const char* kAlgorithms = "max-margin, projection, mwal, mmp, maxent, maxcausalent";

// Everything one learning run needs, kept alive for the learner's lifetime.
struct Session {
  gw::GridWorld world;
  engine::TabularMdp mdp;
  gw::DemonstrationSet demos;
  engine::FeatureExpectationEstimate estimate;  // scaled by (1−γ)
  std::unique_ptr<ln::Planner> planner;
  std::unique_ptr<ln::Learner> learner;
  Json options = Json::object();
};

Json EstimateJson(const engine::FeatureExpectationEstimate& e) {
  return Json{{"count", e.count},           {"min_length", e.min_length},
              {"max_length", e.max_length}, {"tail_horizon", e.tail_horizon},
              {"truncated", e.truncated},   {"max_missing_tail_unscaled", e.max_missing_tail},
              {"scaled", e.scaled}};
}

void MakeLearner(const std::string& algo, const Args& a, Session& s) {
  const int iterations = static_cast<int>(Unwrap(a.GetInt("iterations", -1'000'000, 1'000'000)));
  const double epsilon = Unwrap(a.GetDouble("epsilon"));
  const uint64_t seed = static_cast<uint64_t>(Unwrap(a.GetInt("seed", 0, INT64_MAX)));
  s.options = Json{{"iterations", iterations}, {"epsilon", epsilon}, {"seed", seed}};
  if (iterations <= 0) throw CommandError{"--iterations must be at least 1 (got " + std::to_string(iterations) + ")"};
  if (!(epsilon > 0.0)) throw CommandError{"--epsilon must be > 0 (got " + a.Get("epsilon") + ")"};
  s.planner = std::make_unique<ln::TabularPlanner>(s.mdp);
  if (algo == "max-margin" || algo == "projection") {
    ln::AbbeelNgOptions o;
    o.method = algo == "max-margin" ? ln::AbbeelNgMethod::kMaxMargin : ln::AbbeelNgMethod::kProjection;
    o.epsilon = epsilon;
    o.max_iterations = iterations;
    o.seed = seed;
    s.learner = Unwrap(ln::AbbeelNgLearner::Create(*s.planner, s.estimate.mu, o));
    return;
  }
  if (algo == "mwal") {
    ln::MwalOptions o;
    o.iterations = iterations;
    s.learner = Unwrap(ln::MwalLearner::Create(*s.planner, s.estimate.mu, o));
    return;
  }
  if (algo == "mmp") {
    ln::MmpOptions o;
    o.rate = Unwrap(a.GetDouble("rate"));
    o.regularization = Unwrap(a.GetDouble("lambda"));
    o.max_iterations = iterations;
    s.options["rate"] = o.rate;
    s.options["lambda"] = o.regularization;
    s.options["step_rule"] = "rate/sqrt(t)";
    s.learner = Unwrap(ln::MmpLearner::Create(
        {{s.planner.get(), s.estimate.mu, ln::OffPathLoss(s.mdp.num_states(), s.demos.trajectories), 1.0}}, o));
    return;
  }
  if (algo == "maxent" || algo == "maxcausalent") {
    ln::MaxEntOptions o;
    o.variant = algo == "maxent" ? ln::MaxEntVariant::kMaxEnt : ln::MaxEntVariant::kMaxCausalEnt;
    o.optimizer = ln::MaxEntOptimizer::kAdam;
    o.learning_rate = Unwrap(a.GetDouble("rate"));
    o.gradient_tolerance = epsilon;
    o.max_iterations = iterations;
    s.options["rate"] = o.learning_rate;
    s.options["optimizer"] = "adam";
    s.learner = Unwrap(ln::MaxEntLearner::Create(s.mdp, s.demos.trajectories, o));
    return;
  }
  throw CommandError{"unknown --algo \"" + algo + "\" (" + kAlgorithms + ")", 2};
}

std::string ProgressLine(const std::string& algo, const ln::IterationRecord& r) {
  std::ostringstream os;
  os << algo << " iteration " << r.iteration << ": " << r.objective_name << " " << r.objective;
  for (const auto& [k, v] : r.extras) os << ", " << k << " " << v;
  if (r.planner.sweeps) os << ", planner " << r.planner.sweeps << " sweeps " << r.planner.seconds << " s";
  os << ", " << r.seconds << " s" << (r.converged ? " (converged)" : "") << "\n";
  return os.str();
}

int Learn(const Args& a, std::ostream& out, std::ostream& err) {
  const auto t0 = std::chrono::steady_clock::now();
  Session s;
  const std::string scenario_path = a.Get("scenario");
  const std::string demos_path = a.Get("demos");
  s.world = Unwrap(gw::LoadScenario(scenario_path));
  s.mdp = Unwrap(gw::BuildMdp(s.world));
  std::string warning;
  s.demos = Unwrap(gw::LoadDemonstrations(demos_path, s.world, &warning));
  if (!warning.empty())
    throw CommandError{warning + "; the demonstrations come from another scenario (regenerate them "
                                 "with apprentice demonstrate)"};
  if (s.demos.trajectories.empty()) throw CommandError{demos_path + ": holds no demonstrations"};
  if (s.mdp.num_features() == 0) throw CommandError{scenario_path + ": the scenario has no features"};
  engine::EmpiricalOptions eo;
  eo.gamma = s.mdp.gamma;
  eo.scale = true;
  s.estimate = Unwrap(engine::EmpiricalFeatureExpectations(s.mdp, s.demos.trajectories, eo));
  if (s.estimate.truncated)
    err << "warning: " << s.estimate.truncated << " of " << s.estimate.count
        << " demonstrations are shorter than " << s.estimate.tail_horizon
        << " steps and do not end at a terminal state; mu_E is biased low by up to "
        << s.estimate.max_missing_tail * (1.0 - s.mdp.gamma) << " per feature (scaled)\n";
  const std::string algo = a.Get("algo");
  MakeLearner(algo, a, s);

  const std::string out_path = a.Get("out");
  Check(ln::RunToCompletion(*s.learner, {}, [&](const ln::IterationRecord& r) {
    err << ProgressLine(algo, r);
  }));
  ln::LearningRun run;
  run.algorithm = s.learner->Name();
  run.options = s.options;
  run.scenario = s.world.name;
  run.scenario_digest = Hex(gw::Digest(s.world));
  run.feature_names = s.mdp.feature_names;
  run.gamma = s.mdp.gamma;
  run.scaled = true;
  run.mu_expert = s.estimate.mu;
  run.demonstrations = EstimateJson(s.estimate);
  run.demonstrations["file"] = demos_path;
  run.history = s.learner->History();
  run.learned = s.learner->Learned();
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Check(ln::SaveLearningRun(out_path, run));
  const ln::IterationRecord& last = *run.history.back();
  Json summary{{"written", out_path},
               {"algorithm", run.algorithm},
               {"iterations", static_cast<int>(run.history.size())},
               {"converged", run.learned.converged},
               {"objective_name", last.objective_name},
               {"objective", last.objective},
               {"weights", VectorJson(run.learned.weights)},
               {"seconds", run.seconds}};
  if (run.learned.lambda.size()) {
    summary["mix_distance"] = (run.learned.mu_mix - run.mu_expert).norm();
    summary["closest_single"] = run.learned.closest_single;
  }
  out << summary.dump() << "\n";
  return 0;
}

int Evaluate(const Args& a, std::ostream& out, std::ostream& err) {
  const std::string scenario_path = a.Get("scenario");
  const std::string result_path = a.Get("result");
  const gw::GridWorld world = Unwrap(gw::LoadScenario(scenario_path));
  const engine::TabularMdp mdp = Unwrap(gw::BuildMdp(world));
  const ln::LearningRun run = Unwrap(ln::LoadLearningRun(result_path));
  if (run.scenario_digest != Hex(gw::Digest(world)))
    throw CommandError{result_path + ": learned in another scenario (digest " + run.scenario_digest +
                       ", " + scenario_path + " has " + Hex(gw::Digest(world)) + ")"};
  if (run.feature_names != mdp.feature_names)
    throw CommandError{result_path + ": its features differ from the scenario's"};
  if (run.learned.policies.empty() || run.learned.lambda.size() == 0)
    throw CommandError{result_path + ": holds no policy to evaluate"};
  for (const auto& p : run.learned.policies)
    if (p->num_states() != mdp.num_states() || p->num_actions() != mdp.num_actions())
      throw CommandError{result_path + ": a policy does not match the scenario's states and actions"};
  const double scale = 1.0 - mdp.gamma;

  // exact feature expectations of the mixture (drawn once at t = 0): Σ λ_j μ(π_j)
  Eigen::VectorXd mu_mix = Eigen::VectorXd::Zero(mdp.num_features());
  for (size_t j = 0; j < run.learned.policies.size(); ++j)
    mu_mix += run.learned.lambda[static_cast<Eigen::Index>(j)] *
              Unwrap(engine::FeatureExpectations(mdp, *run.learned.policies[j])) * scale;
  const int single = run.learned.closest_single >= 0 ? run.learned.closest_single : 0;
  const Eigen::VectorXd mu_single =
      Unwrap(engine::FeatureExpectations(mdp, *run.learned.policies[static_cast<size_t>(single)])) * scale;
  Json report{{"scenario", scenario_path},
              {"result", result_path},
              {"algorithm", run.algorithm},
              {"scaled", true},
              {"components", static_cast<int>(run.learned.policies.size())},
              {"distance_to_demonstrations", (mu_mix - run.mu_expert).norm()},
              {"closest_single", single},
              {"closest_single_distance_to_demonstrations", (mu_single - run.mu_expert).norm()}};
  if (world.true_weights.size()) {
    const Eigen::VectorXd& w = world.true_weights;
    engine::ValueIterationOptions o;
    o.tolerance = 1e-10;
    const engine::Reward r = engine::LinearReward(mdp, w);
    const engine::ValueIterationResult expert = engine::SolveValueIteration(mdp, r, o);
    const Eigen::VectorXd mu_expert = Unwrap(engine::FeatureExpectations(mdp, expert.greedy)) * scale;
    const double expert_value = w.dot(mu_expert);
    const double learned_value = w.dot(mu_mix);
    report["true_value_expert"] = expert_value;
    report["true_value_learned"] = learned_value;
    report["true_value_closest_single"] = w.dot(mu_single);
    report["value_ratio"] = expert_value != 0.0 ? learned_value / expert_value : 0.0;
    report["distance_to_expert"] = (mu_mix - mu_expert).norm();
    err << "true value (scaled): learned mixture " << learned_value << ", expert " << expert_value
        << ", feature-expectation distance to the expert " << (mu_mix - mu_expert).norm() << "\n";
  } else {
    err << "the scenario has no true weights: only feature-expectation distances are reported\n";
  }
  out << report.dump() << "\n";
  return 0;
}

}  // namespace

void AddLearnCommands(std::map<std::string, Command>& commands) {
  commands.emplace(
      "learn",
      Command{CommandSpec("apprentice learn --scenario S --demos D --algo A [--iterations K] "
                          "[--epsilon E] [--seed N] --out R",
                          "Learns reward weights from demonstrations. One progress line per "
                          "iteration on stderr, a JSON summary on stdout, the full run in R. "
                          "Feature expectations are scaled by (1 - gamma) (Abbeel & Ng's units).",
                          {{"scenario", "S", "scenario file", "", true},
                           {"demos", "D", "demonstrations file (recorded in S)", "", true},
                           {"algo", "A", kAlgorithms, "", true},
                           {"iterations", "K", "iteration budget (planner calls)", "30"},
                           {"epsilon", "E", "Abbeel & Ng: stop at margin t <= E; MaxEnt: stop at "
                                            "gradient norm <= E", "0.001"},
                           {"seed", "N", "seed (random initial policy, sampling)", "0"},
                           {"rate", "R", "MaxEnt: Adam step size; MMP: r in alpha_t = r/sqrt(t)", "0.1"},
                           {"lambda", "L", "MMP: L2 regulariser (slack weight C = 1/L)", "0.01"},
                           {"out", "R", "result file to write", "", true}}),
              Learn});
  commands.emplace(
      "evaluate",
      Command{CommandSpec("apprentice evaluate --scenario S --result R",
                          "Evaluates a learned (mixed) policy exactly: its feature-expectation "
                          "distance to the demonstrations and, when S has true weights, its true "
                          "value against the expert's (all scaled by 1 - gamma).",
                          {{"scenario", "S", "scenario file", "", true},
                           {"result", "R", "result file written by apprentice learn", "", true}}),
              Evaluate});
}

}  // namespace apprentice::cli
