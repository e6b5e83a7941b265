#include "cli/learn_commands.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "cli/task_commands.h"
#include "engine/json_io.h"
#include "engine/learners/abbeel_ng.h"
#include "engine/learners/maxent.h"
#include "engine/learners/metrics.h"
#include "engine/learners/mmp.h"
#include "engine/learners/mwal.h"
#include "engine/learners/registry.h"
#include "engine/learners/results_io.h"
#include "engine/learners/tabular_planner.h"
#include "engine/solvers.h"
#include "engine/trajectory.h"
#include "engine/visitation.h"
#include "tasks/gridworld/gridworld.h"
#include "tasks/gridworld/learning.h"
#include "tasks/registry.h"

namespace apprentice::cli {
namespace {

using engine::Json;
using namespace tasks::batch;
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

// builds the learner through the registry (engine/learners/registry.h); the CLI keeps its own
// option names and messages, and records the options the run used in the result file
void MakeLearner(const std::string& algo, const Args& a, Session& s) {
  const int iterations = static_cast<int>(Unwrap(a.GetInt("iterations", -1'000'000, 1'000'000)));
  const double epsilon = Unwrap(a.GetDouble("epsilon"));
  const uint64_t seed = static_cast<uint64_t>(Unwrap(a.GetInt("seed", 0, INT64_MAX)));
  s.options = Json{{"iterations", iterations}, {"epsilon", epsilon}, {"seed", seed}};
  if (iterations <= 0) throw CommandError{"--iterations must be at least 1 (got " + std::to_string(iterations) + ")"};
  if (!(epsilon > 0.0)) throw CommandError{"--epsilon must be > 0 (got " + a.Get("epsilon") + ")"};
  const ln::LearnerInfo* info = ln::FindLearner(algo);
  if (!info) throw CommandError{"unknown --algo \"" + algo + "\" (" + kAlgorithms + ")", 2};
  if (info->requirements.features_more_is_better && !gw::FeaturesMoreIsBetter(s.world))
    throw CommandError{"--algo " + algo + " assumes features where more is better (rewards w >= 0); this "
                       "scenario's true weights or terrain features include costs (tasks/gridworld/learning.h)"};
  ln::ParamValues values{{"iterations", iterations}};
  if (info->Param("epsilon")) values["epsilon"] = epsilon;
  if (info->Param("seed")) {
    if (seed > 9007199254740991ull) throw CommandError{"--seed must be at most 2^53 - 1 = 9007199254740991"};
    values["seed"] = static_cast<double>(seed);
  }
  if (algo == "mmp") {
    values["rate"] = Unwrap(a.GetDouble("rate"));
    values["lambda"] = Unwrap(a.GetDouble("lambda"));
    s.options["rate"] = values["rate"];
    s.options["lambda"] = values["lambda"];
    s.options["step_rule"] = "rate/sqrt(t)";
  }
  if (algo == "maxent" || algo == "maxcausalent") {
    values["rate"] = Unwrap(a.GetDouble("rate"));
    s.options["rate"] = values["rate"];
    s.options["optimizer"] = "adam";
  }
  if (a.Has("require-terminal")) {
    if (algo != "maxent") throw CommandError{"--require-terminal applies to --algo maxent only"};
    values["require_terminal"] = 1.0;
    s.options["require_terminal"] = true;
  }
  s.planner = std::make_unique<ln::TabularPlanner>(s.mdp);
  ln::LearningProblem problem;
  problem.planner = s.planner.get();
  problem.mu_expert = s.estimate.mu;
  problem.demonstrations = &s.demos.trajectories;
  problem.mdp = &s.mdp;
  Result<std::unique_ptr<ln::Learner>> learner = ln::MakeLearner(algo, values, problem);
  if (!learner) throw CommandError{learner.error().message};
  s.learner = std::move(*learner);
}

std::string ProgressLine(const std::string& algo, const ln::IterationRecord& r) {
  std::ostringstream os;
  os << algo << " iteration " << r.iteration << ": " << r.objective_name << " " << r.objective;
  for (const auto& [k, v] : r.extras) os << ", " << k << " " << v;
  if (r.planner.sweeps) os << ", planner " << r.planner.sweeps << " solves " << r.planner.seconds << " s";
  os << ", " << r.seconds << " s" << (r.converged ? " (converged)" : "") << "\n";
  return os.str();
}

// (1−γ) μ(π*) of the optimal policy under `weights`: policy iteration to a certified fixed point,
// ties within 1e-10 of the value scale to the lowest action (engine/solvers.h), so a re-run
// reproduces μ_E to round-off
Eigen::VectorXd ExactExpertFeatures(const engine::TabularMdp& mdp, const Eigen::VectorXd& weights,
                                    std::ostream& err) {
  // a line before and after: on a 1024² world this takes about a minute (docs/solvers.md)
  err << "expert: policy iteration to a certified optimum over " << mdp.num_states() << " states\n" << std::flush;
  const auto t0 = std::chrono::steady_clock::now();
  const engine::PolicyIterationResult expert =
      Unwrap(engine::SolvePolicyIteration(mdp, engine::LinearReward(mdp, weights)));
  err << "expert: " << expert.improvements << " improvements, "
      << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";
  return Unwrap(engine::FeatureExpectations(mdp, expert.greedy)) * (1.0 - mdp.gamma);
}

int Learn(const Args& a, std::ostream& out, std::ostream& err) {
  const tasks::TaskInfo& task = TaskArg(a);
  if (!ServedByScenarioCommands(task)) return LearnTask(task, a, out, err);
  if (a.Has("preset") || a.Has("world") || !a.Positional().empty())
    throw CommandError{"--preset, --world and name=value parameters are for --task ID (" + tasks::DefaultTask().id +
                           " learns from --scenario S --demos D with --iterations, --epsilon, ...)",
                       2};
  RequireOption(a, "scenario", "S");
  RequireOption(a, "out", "R");
  const std::string expert = a.Get("expert");
  if (expert != "demos" && expert != "exact")
    throw CommandError{"--expert must be demos or exact (got \"" + expert + "\")", 2};
  if (expert == "demos") RequireOption(a, "demos", "D");
  const auto t0 = std::chrono::steady_clock::now();
  Session s;
  const std::string scenario_path = a.Get("scenario");
  const std::string demos_path = a.Has("demos") ? a.Get("demos") : "";
  s.world = Unwrap(gw::LoadScenario(scenario_path));
  s.mdp = Unwrap(gw::BuildMdp(s.world));
  if (s.mdp.num_features() == 0) throw CommandError{scenario_path + ": the scenario has no features"};
  if (!demos_path.empty()) {
    std::string warning;
    s.demos = Unwrap(gw::LoadDemonstrations(demos_path, s.world, &warning));
    if (!warning.empty())
      throw CommandError{warning + "; the demonstrations come from another scenario (regenerate them "
                                   "with apprentice demonstrate)"};
    if (s.demos.trajectories.empty()) throw CommandError{demos_path + ": holds no demonstrations"};
  }
  Json demonstrations_json;
  if (expert == "exact") {
    // μ_E of the expert itself: no sampling error (what Abbeel & Ng's Fig. 3 measures against)
    if (s.world.true_weights.size() == 0)
      throw CommandError{scenario_path + ": --expert exact needs the scenario's true weights, and it has none"};
    const std::string algo = a.Get("algo");
    if (s.demos.trajectories.empty() && (algo == "mmp" || algo == "maxent" || algo == "maxcausalent"))
      throw CommandError{"--algo " + algo + " learns from state sequences: give --demos D as well as --expert exact"};
    s.estimate.mu = ExactExpertFeatures(s.mdp, s.world.true_weights, err);
    s.estimate.scaled = true;
    demonstrations_json = {{"expert", "exact"}, {"solver", "policy iteration, ties within 1e-10 of the value scale"}};
    if (!demos_path.empty()) demonstrations_json["file"] = demos_path;
  } else {
    engine::EmpiricalOptions eo;
    eo.gamma = s.mdp.gamma;
    eo.scale = true;
    s.estimate = Unwrap(engine::EmpiricalFeatureExpectations(s.mdp, s.demos.trajectories, eo));
    if (s.estimate.truncated)
      err << "warning: " << s.estimate.truncated << " of " << s.estimate.count
          << " demonstrations are shorter than " << s.estimate.tail_horizon
          << " steps and do not end at a terminal state; mu_E is biased low by up to "
          << s.estimate.max_missing_tail * (1.0 - s.mdp.gamma) << " per feature (scaled)\n";
    demonstrations_json = EstimateJson(s.estimate);
    demonstrations_json["file"] = demos_path;
  }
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
  run.demonstrations = demonstrations_json;
  run.history = s.learner->History();
  run.learned = s.learner->Learned();
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Check(ln::SaveLearningRun(out_path, run));
  if (a.Has("csv")) Check(ln::SaveIterationRecordsCsv(a.Get("csv"), run.feature_names, run.mu_expert, run.history));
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
  out << engine::DumpJson(summary) << "\n";
  return 0;
}

int Evaluate(const Args& a, std::ostream& out, std::ostream& err) {
  if (const tasks::TaskInfo& task = TaskArg(a); !ServedByScenarioCommands(task)) NoGenericCommand("evaluate", task);
  RequireOption(a, "scenario", "S");
  RequireOption(a, "result", "R");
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

  // exact feature expectations of the mixture (drawn once at t = 0), the distances and, with true
  // weights, the value difference and the policy agreement (engine/learners/metrics.h)
  auto metrics = ln::ComputeMetrics(mdp, run.mu_expert, run.learned, world.true_weights, /*scaled=*/true);
  if (!metrics.ok()) throw CommandError{result_path + ": " + metrics.error().message};
  const ln::LearnedMetrics& m = *metrics;
  const int single = run.learned.closest_single >= 0 ? run.learned.closest_single : 0;
  const Eigen::VectorXd mu_single =
      Unwrap(engine::FeatureExpectations(mdp, *run.learned.policies[static_cast<size_t>(single)])) * scale;
  Json report{{"scenario", scenario_path},
              {"result", result_path},
              {"algorithm", run.algorithm},
              {"scaled", true},
              {"components", static_cast<int>(run.learned.policies.size())},
              {"distance_to_demonstrations", m.mu_distance_l2},
              {"mu_distance_linf", m.mu_distance_linf},
              {"closest_single", single},
              {"closest_single_distance_to_demonstrations", (mu_single - run.mu_expert).norm()}};
  if (m.has_truth) {
    const Eigen::VectorXd& w = world.true_weights;
    report["true_value_expert"] = m.value_expert;
    report["true_value_learned"] = m.value_learned;
    report["true_value_closest_single"] = w.dot(mu_single);
    report["value_ratio"] = m.value_expert != 0.0 ? m.value_learned / m.value_expert : 0.0;
    report["value_difference"] = m.value_difference;
    report["policy_agreement"] = m.policy_agreement;
    report["distance_to_expert"] = (m.mu_mix - m.mu_optimal).norm();
    err << "true value (scaled): learned mixture " << m.value_learned << ", expert " << m.value_expert
        << ", feature-expectation distance to the expert " << (m.mu_mix - m.mu_optimal).norm()
        << ", policy agreement " << m.policy_agreement << "\n";
  } else {
    err << "the scenario has no true weights: only feature-expectation distances are reported\n";
  }
  out << engine::DumpJson(report) << "\n";
  return 0;
}

}  // namespace

void AddLearnCommands(std::map<std::string, Command>& commands) {
  commands.emplace(
      "learn",
      Command{CommandSpec("apprentice learn --scenario S (--demos D | --expert exact) --algo A [--iterations K] "
                          "[--epsilon E] [--seed N] [--require-terminal] --out R [--csv FILE]\n"
                          "       apprentice learn --task ID [--preset P | --world FILE] [--demos D] --algo A "
                          "[name=value ...] [--out R] [--csv FILE]",
                          "Learns reward weights from demonstrations. One progress line per "
                          "iteration on stderr, a JSON summary on stdout, the full run in R. "
                          "Feature expectations are scaled by (1 - gamma) (Abbeel & Ng's units).\n\n"
                          "With --task ID (another task than the default): the task's preset P (default: "
                          "its first) or world FILE, its demonstrations D (else the preset's own), one of "
                          "the learners the task offers, its parameters as name=value (iterations=5); "
                          "prints the whole run (format apprentice.learning_result, with \"task\") on "
                          "stdout, and writes it to R too when given.",
                          {{"task", "ID", "the task (" + tasks::TaskIds() + ")", tasks::DefaultTask().id},
                           {"scenario", "S", "scenario file (required without --task)"},
                           {"demos", "D", "demonstrations file (recorded in S; required without --task "
                                          "unless --expert exact)"},
                           {"expert", "demos|exact", "mu_E from the demonstrations, or the scenario expert's "
                                                     "exact feature expectations (needs true weights; policy "
                                                     "iteration to a certified optimum)", "demos"},
                           {"preset", "P", "--task: the task's preset to learn on"},
                           {"world", "FILE", "--task: the task's world file to learn on"},
                           {"algo", "A", std::string(kAlgorithms) + "; with --task: one the task offers", "", true},
                           {"iterations", "K", "iteration budget (planner calls)", "30"},
                           {"epsilon", "E", "Abbeel & Ng: stop at margin t <= E; MaxEnt: stop at "
                                            "gradient norm <= E", "0.001"},
                           {"seed", "N", "seed (random initial policy, sampling)", "0"},
                           {"rate", "R", "MaxEnt: Adam step size; MMP: r in alpha_t = r/sqrt(t)", "0.1"},
                           {"lambda", "L", "MMP: L2 regulariser (slack weight C = 1/L)", "0.01"},
                           {"require-terminal", "", "MaxEnt: count only paths that end in a terminal "
                                                    "state (Ziebart's goal-conditioned form)"},
                           {"out", "R", "result file to write (required without --task)"},
                           {"csv", "FILE", "also write the iteration records as CSV"}}),
              Learn});
  commands.emplace(
      "evaluate",
      Command{CommandSpec("apprentice evaluate --scenario S --result R",
                          "Evaluates a learned (mixed) policy exactly: its feature-expectation "
                          "distance to the demonstrations and, when S has true weights, its true "
                          "value against the expert's (all scaled by 1 - gamma). The default task's "
                          "only: --task ID names the commands another task offers instead.",
                          {{"task", "ID", "the task (" + tasks::TaskIds() + ")", tasks::DefaultTask().id},
                           {"scenario", "S", "scenario file (required)"},
                           {"result", "R", "result file written by apprentice learn (required)"}}),
              Evaluate});
  AddReproduceCommand(commands);
}

}  // namespace apprentice::cli
