#include "cli/commands.h"

#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "cli/fleet_command.h"
#include "cli/imitate_command.h"
#include "cli/learn_commands.h"
#include "cli/task_commands.h"
#include "engine/assert.h"
#include "engine/json_io.h"
#include "engine/solvers.h"
#include "engine/trajectory.h"
#include "engine/visitation.h"
#include "tasks/batch/args.h"
#include "tasks/batch/command.h"
#include "tasks/gridworld/gridworld.h"
#include "tasks/registry.h"

namespace apprentice::cli {
namespace {

using engine::Json;
using namespace tasks::batch;
namespace gw = tasks::gridworld;

constexpr const char* kVersionText = "apprentice 0.1.0";

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

Json VectorJson(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

Json FeatureMap(const std::vector<std::string>& names, const Eigen::VectorXd& v) {
  Json j = Json::object();
  for (size_t i = 0; i < names.size(); ++i) j[names[i]] = v[static_cast<Eigen::Index>(i)];
  return j;
}

// ---- weights files ----
constexpr const char* kWeightsFormat = "apprentice.weights";

Eigen::VectorXd LoadWeights(const std::string& path, int expected) {
  Eigen::VectorXd w;
  Check(engine::LoadJsonDocument(path, [&](const engine::JsonCursor& root) {
    engine::CheckHeader(root, kWeightsFormat, 1);
    const engine::JsonCursor list = root["weights"];
    if (list.ArraySize() != static_cast<size_t>(expected))
      list.Fail(std::to_string(expected) + " weights (one per feature of the scenario)");
    w.resize(expected);
    for (int i = 0; i < expected; ++i) w[i] = list.At(i).Number();
  }));
  return w;
}

// ---- rendering a world as text (progress output for people) ----
std::string AsciiMap(const gw::GridWorld& world, const engine::Policy* policy) {
  static const char* kArrows[] = {">", "^", "<", "v", "o"};
  std::string out;
  for (int y = world.height - 1; y >= 0; --y) {
    out += "  ";
    for (int x = 0; x < world.width; ++x) {
      const gw::Cell c{x, y};
      if (world.goal && *world.goal == c) {
        out += "G ";
      } else if (policy) {
        out += kArrows[policy->MostLikely(world.StateOf(c))];
        out += world.terrains[world.TerrainAt(c)].name[0];
      } else {
        out += world.terrains[world.TerrainAt(c)].name[0];
        out += ' ';
      }
    }
    out += "\n";
  }
  return out;
}

// ---- subcommands ----
struct Loaded {
  gw::GridWorld world;
  engine::TabularMdp mdp;
};

Loaded LoadScenarioAndMdp(const std::string& path) {
  Loaded l;
  l.world = Unwrap(gw::LoadScenario(path));
  l.mdp = Unwrap(gw::BuildMdp(l.world));
  return l;
}

Eigen::VectorXd TrueWeights(const gw::GridWorld& world, const std::string& path) {
  if (world.true_weights.size() == 0)
    throw CommandError{path + ": the scenario has no true weights; pass --weights FILE"};
  return world.true_weights;
}

engine::ValueIterationResult SolveExpert(const engine::TabularMdp& mdp, const Eigen::VectorXd& w,
                                         double tolerance, std::ostream& err) {
  const auto t0 = std::chrono::steady_clock::now();
  engine::ValueIterationOptions options;
  options.tolerance = tolerance;
  engine::ValueIterationResult vi = engine::SolveValueIteration(mdp, engine::LinearReward(mdp, w), options);
  err << "value iteration: " << mdp.num_states() << " states, " << vi.sweeps << " sweeps, residual "
      << vi.residual << (vi.converged ? "" : " (NOT converged)") << ", " << Seconds(t0) << " s\n";
  if (!vi.converged) throw CommandError{"value iteration did not converge (NaN reward or sweep budget)"};
  return vi;
}

int Generate(const Args& a, std::ostream& out, std::ostream& err) {
  if (a.Positional().size() != 1 || a.Positional()[0] != tasks::DefaultTask().id)
    throw CommandError{"generate needs a task: apprentice generate gridworld --preset ... --out FILE", 2};
  const std::string preset = a.Get("preset");
  gw::GridWorld world;
  if (preset == "abbeel-ng") {
    const long long size = IntArg(a, "size", 2, gw::kMaxSquareSide);
    const long long macro = IntArg(a, "macro", 1, size);
    world = gw::AbbeelNgWorld(static_cast<uint64_t>(IntArg(a, "seed", 0, INT64_MAX)),
                              static_cast<int>(size), static_cast<int>(macro),
                              DoubleArg(a, "slip"), DoubleArg(a, "gamma"));
  } else if (preset == "toy-navigation") {
    world = gw::ToyNavigationWorld();
  } else if (preset == "empty") {
    world.name = "empty";
    world.width = static_cast<int>(IntArg(a, "size", 1, gw::kMaxSquareSide));
    world.height = world.width;
    world.slip = DoubleArg(a, "slip");
    world.gamma = DoubleArg(a, "gamma");
  } else {
    throw CommandError{"unknown --preset \"" + preset + "\" (abbeel-ng, toy-navigation, empty)", 2};
  }
  if (a.Has("slip") && preset != "abbeel-ng") world.slip = DoubleArg(a, "slip");
  if (a.Has("gamma") && preset != "abbeel-ng") world.gamma = DoubleArg(a, "gamma");
  if (a.Has("name")) world.name = a.Get("name");
  Check(world.Validate());
  const std::string path = a.Get("out");
  Check(gw::SaveScenario(path, world));
  err << "wrote " << path << ": " << world.width << "x" << world.height << " " << world.name << ", "
      << world.NumFeatures() << " features\n";
  out << Json{{"written", path},
              {"name", world.name},
              {"width", world.width},
              {"height", world.height},
              {"states", world.NumCells()},
              {"features", world.NumFeatures()},
              {"has_true_weights", world.true_weights.size() > 0}}
             .dump(-1, ' ', false, Json::error_handler_t::replace)  // as engine::DumpJson
      << "\n";
  return 0;
}

int Demonstrate(const Args& a, std::ostream& out, std::ostream& err) {
  const int count = static_cast<int>(IntArg(a, "count", 1, 1'000'000));
  const uint64_t seed = static_cast<uint64_t>(IntArg(a, "seed", 0, INT64_MAX));
  const int given_length = a.Has("length") ? static_cast<int>(IntArg(a, "length", 1, 10'000'000)) : 0;
  const std::string path = a.Get("scenario");
  Loaded l = LoadScenarioAndMdp(path);
  const Eigen::VectorXd w = TrueWeights(l.world, path);
  const int length = given_length ? given_length : engine::HorizonForTail(l.mdp.gamma, 0.01);
  const engine::ValueIterationResult expert = SolveExpert(l.mdp, w, 1e-8, err);
  gw::DemonstrationSet demos;
  demos.source = "expert";
  demos.trajectories = engine::SampleTrajectories(l.mdp, expert.greedy, count, length, seed);
  const std::string out_path = a.Get("out");
  Check(gw::SaveDemonstrations(out_path, l.world, demos));
  size_t total = 0, shortest = SIZE_MAX, longest = 0;
  for (const auto& tr : demos.trajectories) {
    total += tr.states.size();
    shortest = std::min(shortest, tr.states.size());
    longest = std::max(longest, tr.states.size());
  }
  err << "wrote " << out_path << ": " << count << " expert demonstrations of up to " << length
      << " states\n";
  out << Json{{"written", out_path},
              {"count", count},
              {"seed", seed},
              {"max_length", length},
              {"states", total},
              {"shortest", shortest},
              {"longest", longest}}
             .dump(-1, ' ', false, Json::error_handler_t::replace)  // as engine::DumpJson
      << "\n";
  return 0;
}

Json SolutionJson(const gw::GridWorld& world, const engine::TabularMdp& mdp,
                  const engine::ValueIterationResult& vi, const Eigen::VectorXd& weights,
                  const Eigen::VectorXd& mu) {
  Json policy = Json::array();
  Json values = Json::array();
  for (int y = world.height - 1; y >= 0; --y) {
    Json prow = Json::array(), vrow = Json::array();
    for (int x = 0; x < world.width; ++x) {
      const engine::StateId s = world.StateOf({x, y});
      prow.push_back(gw::ActionNames()[vi.greedy.Action(s)]);
      vrow.push_back(vi.values[s]);
    }
    policy.push_back(prow);
    values.push_back(vrow);
  }
  return Json{{"format", "apprentice.solution"},
              {"version", 1},
              {"task", tasks::DefaultTask().id},
              {"scenario", world.name},
              {"weights", VectorJson(weights)},
              {"feature_names", mdp.feature_names},
              {"feature_expectations", VectorJson(mu)},
              {"sweeps", vi.sweeps},
              {"residual", vi.residual},
              {"values", values},
              {"policy", policy}};
}

int Solve(const Args& a, std::ostream& out, std::ostream& err) {
  if (const tasks::TaskInfo& task = TaskArg(a); !ServedByScenarioCommands(task)) NoGenericCommand("solve", task);
  RequireOption(a, "scenario", "S");
  const double tolerance = DoubleArg(a, "tolerance");
  if (!(tolerance > 0.0)) throw CommandError{"--tolerance must be > 0", 2};
  const std::string path = a.Get("scenario");
  Loaded l = LoadScenarioAndMdp(path);
  const Eigen::VectorXd w = a.Has("weights") ? LoadWeights(a.Get("weights"), l.mdp.num_features())
                                             : TrueWeights(l.world, path);
  const engine::ValueIterationResult vi = SolveExpert(l.mdp, w, tolerance, err);
  const auto t0 = std::chrono::steady_clock::now();
  const Eigen::VectorXd mu = Unwrap(engine::FeatureExpectations(l.mdp, vi.greedy));
  err << "feature expectations (exact occupancy): " << Seconds(t0) << " s\n";
  if (l.world.NumCells() <= 400) err << AsciiMap(l.world, &vi.greedy);
  Json summary{{"scenario", path},
               {"states", l.mdp.num_states()},
               {"sweeps", vi.sweeps},
               {"residual", vi.residual},
               {"error_bound", vi.error_bound},
               {"expected_value", l.mdp.initial.dot(vi.values)},
               {"feature_names", l.mdp.feature_names},
               {"feature_expectations", VectorJson(mu)},
               {"feature_expectations_scaled", VectorJson(mu * (1.0 - l.mdp.gamma))}};
  if (a.Has("out")) {
    Check(engine::SaveJson(a.Get("out"), SolutionJson(l.world, l.mdp, vi, w, mu)));
    summary["written"] = a.Get("out");
  }
  out << engine::DumpJson(summary) << "\n";
  return 0;
}

Json EstimateJson(const engine::TabularMdp& mdp, const engine::FeatureExpectationEstimate& e) {
  return Json{{"count", e.count},
              {"min_length", e.min_length},
              {"max_length", e.max_length},
              {"tail_horizon", e.tail_horizon},
              {"truncated", e.truncated},
              {"max_missing_tail", e.max_missing_tail},
              {"scaled", e.scaled},
              {"feature_names", mdp.feature_names},
              {"mu", VectorJson(e.mu)}};
}

int Features(const Args& a, std::ostream& out, std::ostream& err) {
  Loaded l = LoadScenarioAndMdp(a.Get("scenario"));
  std::string warning;
  const gw::DemonstrationSet demos = Unwrap(gw::LoadDemonstrations(a.Get("demos"), l.world, &warning));
  if (!warning.empty()) err << "warning: " << warning << "\n";
  engine::EmpiricalOptions options;
  options.gamma = l.mdp.gamma;
  options.scale = a.Has("scale");
  const auto est = Unwrap(engine::EmpiricalFeatureExpectations(l.mdp, demos.trajectories, options));
  if (est.truncated)
    err << "warning: " << est.truncated << " of " << est.count << " demonstrations are shorter than "
        << est.tail_horizon << " steps and do not end at a terminal state; mu is biased low by up to "
        << est.max_missing_tail * (options.scale ? 1.0 - options.gamma : 1.0) << " per feature\n";
  out << engine::DumpJson(EstimateJson(l.mdp, est)) << "\n";
  return 0;
}

// The default headless run: the toy navigation world end to end, with a report.
int Demo(const Args& a, std::ostream& out, std::ostream& err) {
  const std::filesystem::path dir = a.Get("out");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw CommandError{dir.string() + ": cannot create the folder (" + ec.message() + ")"};
  const auto t0 = std::chrono::steady_clock::now();
  gw::GridWorld world = gw::ToyNavigationWorld();
  const std::string scenario = (dir / "scenario.json").string();
  const std::string demos_path = (dir / "demonstrations.json").string();
  const std::string solution_path = (dir / "solution.json").string();
  const std::string report_path = (dir / "report.json").string();
  Check(gw::SaveScenario(scenario, world));
  engine::TabularMdp mdp = Unwrap(gw::BuildMdp(world));
  err << "scenario: " << world.description << "\n" << AsciiMap(world, nullptr);
  const engine::ValueIterationResult expert = SolveExpert(mdp, world.true_weights, 1e-10, err);
  err << "expert policy (arrows) over the terrain (letters):\n" << AsciiMap(world, &expert.greedy);
  gw::DemonstrationSet demos;
  demos.source = "expert";
  demos.trajectories = engine::SampleTrajectories(mdp, expert.greedy, 5, 200, 1);
  Check(gw::SaveDemonstrations(demos_path, world, demos));
  engine::EmpiricalOptions options;
  options.gamma = mdp.gamma;
  const auto est = Unwrap(engine::EmpiricalFeatureExpectations(mdp, demos.trajectories, options));
  const Eigen::VectorXd mu = Unwrap(engine::FeatureExpectations(mdp, expert.greedy));
  Check(engine::SaveJson(solution_path, SolutionJson(world, mdp, expert, world.true_weights, mu)));
  Json report{{"format", "apprentice.report"},
              {"version", 1},
              {"scenario", scenario},
              {"demonstrations", demos_path},
              {"solution", solution_path},
              {"expected_value", mdp.initial.dot(expert.values)},
              {"demonstration_length", est.max_length},
              {"feature_expectations_exact", FeatureMap(mdp.feature_names, mu)},
              {"feature_expectations_demos", FeatureMap(mdp.feature_names, est.mu)},
              {"seconds", Seconds(t0)}};
  Check(engine::SaveJson(report_path, report));
  err << "report written to " << report_path << " (scenario, demonstrations and solution beside it)\n";
  out << engine::DumpJson(Json{{"report", report_path}}) << "\n";
  return 0;
}

std::map<std::string, Command> FoundationCommands() {
  return {
      {"generate",
       {CommandSpec("apprentice generate gridworld --preset NAME [options] --out FILE",
                    "Writes a gridworld scenario. Presets: abbeel-ng (Abbeel & Ng 2004: size×size "
                    "cells, macro-cells, 30% random moves, sparse true weights), toy-navigation "
                    "(the lecture's example), empty.",
                    {{"preset", "NAME", "abbeel-ng | toy-navigation | empty", "abbeel-ng"},
                     {"size", "N", "cells per side (abbeel-ng, empty)", "128"},
                     {"macro", "M", "macro-cell side (abbeel-ng)", "16"},
                     {"slip", "P", "probability of a random move", "0.3"},
                     {"gamma", "G", "discount", "0.99"},
                     {"seed", "K", "seed of the true weights (abbeel-ng)", "0"},
                     {"name", "TEXT", "scenario name"},
                     {"out", "FILE", "scenario file to write", "", true}}),
        Generate}},
      {"demonstrate",
       {CommandSpec("apprentice demonstrate --scenario S --count M --seed K --out D",
                    "Rolls out the scenario's expert (optimal for its true weights; value iteration "
                    "to a Bellman residual of 1e-8) and writes demonstrations.",
                    {{"scenario", "S", "scenario file", "", true},
                     {"count", "M", "number of demonstrations", "10"},
                     {"seed", "K", "random seed", "0"},
                     {"length", "L", "states per demonstration (default: until the discounted tail "
                                     "is below 0.01, 917 for gamma 0.99, or the goal)"},
                     {"out", "D", "demonstrations file to write", "", true}}),
        Demonstrate}},
      {"solve",
       {CommandSpec("apprentice solve --scenario S [--weights W] [--out FILE]",
                    "Value iteration under the true weights (or W), then the greedy policy's exact "
                    "feature expectations. Prints a summary; --out writes values and policy. The "
                    "default task's only: --task ID names the commands another task offers instead.",
                    {{"task", "ID", "the task (" + tasks::TaskIds() + ")", tasks::DefaultTask().id},
                     {"scenario", "S", "scenario file (required)"},
                     {"weights", "W", "weights file (format apprentice.weights); default: the "
                                      "scenario's true weights"},
                     {"tolerance", "T", "Bellman residual to stop at", "1e-8"},
                     {"out", "FILE", "solution file to write"}}),
        Solve}},
      {"features",
       {CommandSpec("apprentice features --scenario S --demos D [--scale]",
                    "Empirical discounted feature expectations of demonstrations (Abbeel & Ng 2004, "
                    "eq. 5): mu = 1/m sum_i sum_t gamma^t phi(s_t).",
                    {{"scenario", "S", "scenario file", "", true},
                     {"demos", "D", "demonstrations file", "", true},
                     {"scale", "", "multiply by (1 - gamma), as Abbeel & Ng report mu"}}),
        Features}},
      {"demo",
       {CommandSpec("apprentice demo [--out DIR]",
                    "The default headless run: the toy navigation world, its expert, five "
                    "demonstrations and their feature expectations, written to DIR.",
                    {{"out", "DIR", "output folder", "out/demo"}}),
        Demo}},
  };
}

// every command: the general ones, then each task's own (TaskInfo::commands); a task's command
// may not shadow another command
const std::map<std::string, Command>& Commands() {
  static const std::map<std::string, Command> commands = [] {
    std::map<std::string, Command> all = FoundationCommands();
    AddLearnCommands(all);
    AddImitateCommand(all);
    AddFleetCommand(all);
    for (const tasks::TaskInfo& task : tasks::Tasks()) {
      if (!task.commands) continue;
      for (TaskCommand& c : task.commands()) {
        const bool added = all.emplace(c.name, std::move(c.command)).second;
        APPRENTICE_ASSERT(added && "a task's batch command has the name of another command");
      }
    }
    return all;
  }();
  return commands;
}

std::string MainHelp() {
  std::ostringstream os;
  os << "usage: apprentice <command> [options]\n\n"
        "Apprentice: learning reward weights from demonstrations.\n\ncommands:\n";
  std::set<std::string> of_tasks;
  for (const tasks::TaskInfo& task : tasks::Tasks())
    if (task.commands)
      for (const TaskCommand& c : task.commands()) of_tasks.insert(c.name);
  for (const auto& [name, cmd] : Commands()) {
    (void)cmd;
    if (!of_tasks.count(name)) os << "  " << name << "\n";
  }
  os << "\nlearn, solve and evaluate take --task ID (" << tasks::TaskIds() << "; default "
     << tasks::DefaultTask().id << ").\n";
  for (const tasks::TaskInfo& task : tasks::Tasks()) {
    if (!task.commands) continue;
    os << "\n" << task.label << ", --task " << task.id << ":\n";
    for (const TaskCommand& c : task.commands()) {
      std::string left = "  " + c.name;
      left.resize(std::max<size_t>(left.size() + 2, 22), ' ');
      os << left << c.brief << "\n";
    }
  }
  os << "\nRun 'apprentice <command> --help' for a command's options.\n";
  return os.str();
}

}  // namespace

bool IsBatchInvocation(const std::vector<std::string>& argv) {
  if (argv.empty()) return false;
  return Commands().count(argv[0]) > 0 || argv[0] == "--help" || argv[0] == "-h" ||
         argv[0] == "--version" || argv[0] == "help";
}

int RunCli(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  if (argv.empty() || argv[0] == "--help" || argv[0] == "-h" || argv[0] == "help") {
    (argv.empty() ? err : out) << MainHelp();
    return argv.empty() ? 2 : 0;
  }
  if (argv[0] == "--version") {
    out << kVersionText << "\n";
    return 0;
  }
  const auto it = Commands().find(argv[0]);
  if (it == Commands().end()) {
    err << "apprentice: unknown command \"" << argv[0] << "\" (see apprentice --help)\n";
    return 2;
  }
  const Command& command = it->second;
  Result<Args> args = command.spec.Parse({argv.begin() + 1, argv.end()});
  if (!args) {
    err << "apprentice " << argv[0] << ": " << args.error().message << "\n";
    return 2;
  }
  if (args->Has("help")) {
    out << command.spec.Help();
    return 0;
  }
  try {
    return command.run(*args, out, err);
  } catch (const CommandError& e) {
    err << "apprentice " << argv[0] << ": error: " << e.message << "\n";
    return e.code;
  } catch (const std::exception& e) {
    err << "apprentice " << argv[0] << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace apprentice::cli
