// apprentice reproduce abbeel-ng: Abbeel & Ng 2004 §4.1, Fig. 3 and Fig. 4 (docs/reproduction-abbeel-ng.md).
//
// Conventions fixed here, so a re-run reproduces to round-off:
//   - the expert is solved exactly (engine::SolvePolicyIteration: Howard's policy iteration to a
//     policy no action improves on by more than 1e-10 × max(1, ‖V‖∞), ties within that band to
//     the lowest action id);
//   - projection runs as the paper's §3.1 states it, without clamping its step c to [0, 1]
//     (--clamp on restores the workbench's default);
//   - every table gives the mean over worlds and its standard error sd/√n.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "cli/learn_commands.h"
#include "cli/png_plot.h"
#include "cli/sweep_shard.h"
#include "engine/json_io.h"
#include "engine/learners/abbeel_ng.h"
#include "engine/learners/tabular_planner.h"
#include "engine/solvers.h"
#include "engine/trajectory.h"
#include "engine/visitation.h"
#include "tasks/gridworld/gridworld.h"

namespace apprentice::cli {
namespace {

using engine::Json;
using namespace tasks::batch;
namespace gw = tasks::gridworld;
namespace ln = learners;

std::vector<int> ParseList(const std::string& text, const std::string& option) {
  std::vector<int> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || v <= 0 || v > 10'000'000)
      throw CommandError{"--" + option + " must be a comma-separated list of positive integers"};
    out.push_back(static_cast<int>(v));
  }
  if (out.empty()) throw CommandError{"--" + option + " is empty"};
  return out;
}

// (1−γ) E_D V^π under w (exact policy evaluation)
double TrueValue(const engine::TabularMdp& mdp, const engine::Reward& r, const engine::Policy& pi) {
  return (1.0 - mdp.gamma) * mdp.initial.dot(Unwrap(engine::EvaluatePolicy(mdp, r, pi)));
}

// the paper's baselines from demonstrations: "mimic the expert" (the demonstrated action where a
// state was seen, else uniform), and per-macro-cell majority vote / empirical action frequencies
// (unseen macro-cells: uniform)
engine::Policy Baseline(const gw::GridWorld& world, const engine::TabularMdp& mdp,
                        const std::vector<engine::Trajectory>& demos, const std::string& kind) {
  const int S = mdp.num_states(), A = mdp.num_actions();
  const int cells = kind == "mimic" ? S : world.MacroColumns() * world.MacroRows();
  auto group = [&](engine::StateId s) {
    if (kind == "mimic") return s;
    const gw::Cell c = world.CellOf(s);
    return (c.x / world.macro_cell) + world.MacroColumns() * (c.y / world.macro_cell);
  };
  Eigen::MatrixXd counts = Eigen::MatrixXd::Zero(cells, A);
  for (const auto& d : demos)
    for (size_t t = 0; t < d.actions.size() && t < d.states.size(); ++t) counts(group(d.states[t]), d.actions[t]) += 1.0;
  engine::PolicyTable table(S, A);
  for (engine::StateId s = 0; s < S; ++s) {
    const auto row = counts.row(group(s));
    const double total = row.sum();
    if (total == 0.0) {
      table.row(s).setConstant(1.0 / A);
    } else if (kind == "macro-stochastic") {
      table.row(s) = row / total;
    } else {  // mimic (the majority action in that state) and macro-majority
      Eigen::Index best = 0;
      row.maxCoeff(&best);
      table.row(s).setZero();
      table(s, best) = 1.0;
    }
  }
  return engine::Policy::Stochastic(std::move(table));
}

// the same MDP with only the features in `keep` (the paper's "IRL using only the non-zero weight
// features": the learner is told which features the true reward uses)
engine::TabularMdp KeepFeatures(const engine::TabularMdp& mdp, const std::vector<int>& keep) {
  engine::FeatureMatrix select(mdp.num_features(), static_cast<int>(keep.size()));
  for (size_t j = 0; j < keep.size(); ++j) select.insert(keep[j], static_cast<int>(j)) = 1.0;
  engine::TabularMdp out = mdp;
  out.state_features = mdp.state_features * select;
  if (mdp.state_action_features.rows() > 0) out.state_action_features = mdp.state_action_features * select;
  out.feature_names.clear();
  for (int j : keep) out.feature_names.push_back(mdp.feature_names[j]);
  return out;
}

// the value of projection + the mixing QP learned from `demos` on `mdp` (its features), under r*
double IrlValue(const engine::TabularMdp& mdp, const engine::TabularMdp& true_mdp, const engine::Reward& r_star,
                const std::vector<engine::Trajectory>& demos, int iterations, bool clamp, uint64_t seed) {
  engine::EmpiricalOptions eo;
  eo.gamma = mdp.gamma;
  eo.scale = true;
  const Eigen::VectorXd mu_hat = Unwrap(engine::EmpiricalFeatureExpectations(mdp, demos, eo)).mu;
  ln::TabularPlanner planner(mdp);
  ln::AbbeelNgOptions o;
  o.method = ln::AbbeelNgMethod::kProjection;
  o.epsilon = 1e-12;
  o.max_iterations = iterations;
  o.seed = seed;
  o.clamp_step = clamp;
  auto learner = Unwrap(ln::AbbeelNgLearner::Create(planner, mu_hat, o));
  Check(ln::RunToCompletion(*learner, {}));
  const ln::LearnedResult learned = learner->Learned();
  double value = 0.0;
  for (size_t j = 0; j < learned.policies.size(); ++j)
    value += learned.lambda[static_cast<Eigen::Index>(j)] * TrueValue(true_mdp, r_star, *learned.policies[j]);
  return value;
}

struct MeanSe {
  double mean = 0.0, se = 0.0;
};
MeanSe Summarise(const std::vector<double>& v) {
  MeanSe out;
  if (v.empty()) return out;
  for (double x : v) out.mean += x;
  out.mean /= static_cast<double>(v.size());
  if (v.size() < 2) return out;
  double ss = 0.0;
  for (double x : v) ss += (x - out.mean) * (x - out.mean);
  out.se = std::sqrt(ss / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
  return out;
}

// Fig. 3's four curves and Fig. 4's five, by their summary.json / CSV keys
constexpr const char* kFig3Keys[4] = {"max_margin_t", "max_margin_mix", "projection_t", "projection_mix"};
constexpr const char* kFig4Keys[5] = {"irl_projection", "irl_nonzero", "mimic", "macro_majority", "macro_stochastic"};

// The sweep's arguments, resolved (the shard manifest's identity of the sweep)
struct Params {
  int size = 0, macro = 0, runs = 0, iterations = 0, fig4_runs = 0;
  uint64_t seed = 0;
  std::vector<int> counts;
  bool clamp = false;
  int Items() const { return std::max(runs, counts.empty() ? 0 : fig4_runs); }  // the worlds
  Json ToJson() const {
    return Json{{"size", size},           {"macro", macro},          {"runs", runs},
                {"iterations", iterations}, {"trajectories", counts}, {"fig4_runs", fig4_runs},
                {"clamp", clamp},         {"seed", seed}};
  }
  static Params FromJson(const Json& j) {
    Params p;
    p.size = j.at("size").get<int>();
    p.macro = j.at("macro").get<int>();
    p.runs = j.at("runs").get<int>();
    p.iterations = j.at("iterations").get<int>();
    p.counts = j.at("trajectories").get<std::vector<int>>();
    p.fig4_runs = j.at("fig4_runs").get<int>();
    p.clamp = j.at("clamp").get<bool>();
    p.seed = j.at("seed").get<uint64_t>();
    return p;
  }
};

// one row of fig3_distance.csv / fig4_value_ratio.csv: what every world contributes
struct Fig3Row {
  std::string method;
  int run = 0, iteration = 0;
  double t = 0.0, mix_distance = 0.0, planner_seconds = 0.0;
};
struct Fig4Row {
  int run = 0, trajectories = 0;
  std::string method;
  double value_ratio = 0.0;
};
constexpr const char* kFig3Header = "method,run,iteration,t,mix_distance,planner_seconds";
constexpr const char* kFig4Header = "run,trajectories,method,value_ratio";

// one world (item `run` of the sweep): Fig. 3's two learners, Fig. 4's demonstration counts
void RunWorld(const Params& p, int run, std::vector<Fig3Row>& fig3, std::vector<Fig4Row>& fig4, std::ostream& err) {
  const gw::GridWorld world = gw::AbbeelNgWorld(p.seed + static_cast<uint64_t>(run), p.size, p.macro);
  const engine::TabularMdp mdp = Unwrap(gw::BuildMdp(world));
  const engine::Reward r_star = engine::LinearReward(mdp, world.true_weights);
  const engine::PolicyIterationResult expert = Unwrap(engine::SolvePolicyIteration(mdp, r_star));
  const Eigen::VectorXd mu_e = Unwrap(engine::FeatureExpectations(mdp, expert.greedy)) * (1.0 - mdp.gamma);
  const double expert_value = TrueValue(mdp, r_star, expert.greedy);
  // Fig. 3: distance to μ_E against iterations, exact μ_E, both methods
  if (run < p.runs) {
    for (const std::string method : {"max-margin", "projection"}) {
      ln::TabularPlanner planner(mdp);
      ln::AbbeelNgOptions o;
      o.method = method == "max-margin" ? ln::AbbeelNgMethod::kMaxMargin : ln::AbbeelNgMethod::kProjection;
      o.epsilon = 1e-12;
      o.max_iterations = p.iterations;
      o.seed = p.seed + 1000 + static_cast<uint64_t>(run);
      o.clamp_step = p.clamp;
      auto learner = Unwrap(ln::AbbeelNgLearner::Create(planner, mu_e, o));
      Check(ln::RunToCompletion(*learner, {}));
      for (const auto& rec : learner->History())
        fig3.push_back({method, run, rec->iteration, rec->objective, rec->Extra("mix_distance"), rec->planner.seconds});
      err << "fig3 run " << run << " " << method << ": t(" << p.iterations << ") = " << fig3.back().t
          << ", mixture distance " << fig3.back().mix_distance << "\n";
    }
  }
  // Fig. 4: value of the learned mixture / the expert's, against the number of demonstrations
  if (run < p.fig4_runs) {
    std::vector<int> nonzero;
    for (int j = 0; j < mdp.num_features(); ++j)
      if (world.true_weights[j] != 0.0) nonzero.push_back(j);
    const engine::TabularMdp mdp_nonzero = KeepFeatures(mdp, nonzero);
    for (int m : p.counts) {
      const auto demos = engine::SampleTrajectories(mdp, expert.greedy, m, engine::HorizonForTail(mdp.gamma, 0.01),
                                                    p.seed + 7919 * static_cast<uint64_t>(run + 1) + static_cast<uint64_t>(m));
      const uint64_t irl_seed = p.seed + 2000 + static_cast<uint64_t>(run);
      std::vector<std::pair<std::string, double>> row{
          {"irl_projection", IrlValue(mdp, mdp, r_star, demos, p.iterations, p.clamp, irl_seed) / expert_value},
          {"irl_nonzero", IrlValue(mdp_nonzero, mdp, r_star, demos, p.iterations, p.clamp, irl_seed) / expert_value}};
      for (const std::string kind : {"mimic", "macro-majority", "macro-stochastic"}) {
        std::string key = kind;
        std::replace(key.begin(), key.end(), '-', '_');
        row.emplace_back(key, TrueValue(mdp, r_star, Baseline(world, mdp, demos, kind)) / expert_value);
      }
      for (const auto& [method, ratio] : row) fig4.push_back({run, m, method, ratio});
      err << "fig4 run " << run << " m = " << m << ": irl " << row[0].second << ", irl non-zero " << row[1].second
          << ", mimic " << row[2].second << ", majority " << row[3].second << ", stochastic " << row[4].second << "\n";
    }
  }
}

// the per-world rows as CSV (fig3_distance.csv, fig4_value_ratio.csv), every number in its
// shortest exact form, so a merge reads back the very doubles the means were computed from
std::pair<std::string, std::string> RowsCsv(const std::vector<Fig3Row>& fig3, const std::vector<Fig4Row>& fig4) {
  std::string a = std::string(kFig3Header) + "\n", b = std::string(kFig4Header) + "\n";
  for (const Fig3Row& r : fig3)
    a += r.method + "," + std::to_string(r.run) + "," + std::to_string(r.iteration) + "," + ExactNumber(r.t) + "," +
         ExactNumber(r.mix_distance) + "," + ExactNumber(r.planner_seconds) + "\n";
  for (const Fig4Row& r : fig4)
    b += std::to_string(r.run) + "," + std::to_string(r.trajectories) + "," + r.method + "," +
         ExactNumber(r.value_ratio) + "\n";
  return {a, b};
}

// everything the unsharded run writes, from the rows of all the worlds in run order: the rows,
// the means and standard errors over the worlds, the figures and summary.json (printed on `out`)
void WriteResults(const Params& p, const std::vector<Fig3Row>& fig3_rows, const std::vector<Fig4Row>& fig4_rows,
                  double seconds, const std::filesystem::path& dir, std::ostream& out) {
  const int size = p.size, runs = p.runs, iterations = p.iterations, fig4_runs = p.fig4_runs;
  const std::vector<int>& counts = p.counts;
  // kFig3Keys → runs (in run order) → iterations; {m, method} → one ratio per run
  std::map<std::pair<std::string, int>, std::vector<double>> by_run;
  for (const Fig3Row& r : fig3_rows) {
    const std::string key = r.method == "max-margin" ? "max_margin" : "projection";
    by_run[{key + "_t", r.run}].push_back(r.t);
    by_run[{key + "_mix", r.run}].push_back(r.mix_distance);
  }
  std::map<std::string, std::vector<std::vector<double>>> curves;
  for (auto& [key_run, curve] : by_run) curves[key_run.first].push_back(std::move(curve));
  std::map<std::pair<int, std::string>, std::vector<double>> ratios;
  for (const Fig4Row& r : fig4_rows) ratios[{r.trajectories, r.method}].push_back(r.value_ratio);

  // means and standard errors over the worlds
  std::ostringstream fig3_mean;
  fig3_mean << "iteration";
  for (const char* k : kFig3Keys) fig3_mean << "," << k << "," << k << "_se";
  fig3_mean << "\n";
  Json fig3_json = Json::array();
  for (int i = 0; i <= iterations && runs > 0; ++i) {
    Json row{{"iteration", i}};
    fig3_mean << i;
    for (const char* k : kFig3Keys) {
      std::vector<double> at_i;
      for (const auto& curve : curves[k]) at_i.push_back(curve[std::min<size_t>(i, curve.size() - 1)]);
      const MeanSe s = Summarise(at_i);
      row[k] = s.mean;
      row[std::string(k) + "_se"] = s.se;
      fig3_mean << "," << s.mean << "," << s.se;
    }
    fig3_mean << "\n";
    fig3_json.push_back(row);
  }
  std::ostringstream fig4_mean;
  fig4_mean << "trajectories";
  for (const char* k : kFig4Keys) fig4_mean << "," << k << "," << k << "_se";
  fig4_mean << "\n";
  Json fig4_json = Json::array();
  for (int m : counts) {
    Json row{{"trajectories", m}};
    fig4_mean << m;
    for (const char* k : kFig4Keys) {
      const MeanSe s = Summarise(ratios[{m, k}]);
      row[k] = s.mean;
      row[std::string(k) + "_se"] = s.se;
      fig4_mean << "," << s.mean << "," << s.se;
    }
    fig4_mean << "\n";
    fig4_json.push_back(row);
  }
  // the figures, drawn by Apprentice itself; each curve says which quantity it is
  if (runs > 0) {
    PlotSpec p3;
    p3.title = "Abbeel & Ng Fig. 3: distance to mu_E (" + std::to_string(size) + "x" + std::to_string(size) +
               ", " + std::to_string(runs) + " worlds, s.e. bars, scaled)";
    p3.x_label = "iteration i";
    p3.y_label = "||mu_E - mu||_2";
    p3.log_y = true;
    p3.legend_top = true;
    const char* labels[4] = {"max-margin: t(i), margin to the hull of mu(0..i-1)",
                             "max-margin: distance of the mixed policy, min over lambda",
                             "projection: t(i) = ||mu_E - mu_bar(i-1)||",
                             "projection: distance of the mixed policy, min over lambda"};
    const uint32_t colors[4] = {0xd62728, 0xff9896, 0x1f77b4, 0x9ec9e2};
    for (int k = 0; k < 4; ++k) {
      PlotSeries ser{labels[k], colors[k], {}, {}};
      for (const auto& row : fig3_json) {
        ser.x.push_back(row["iteration"].get<double>());
        ser.y.push_back(row[kFig3Keys[k]].get<double>());
        ser.error.push_back(row[std::string(kFig3Keys[k]) + "_se"].get<double>());
      }
      p3.series.push_back(ser);
    }
    Check(WritePlotPng((dir / "fig3.png").string(), p3));
  }
  if (!counts.empty()) {
    PlotSpec p4;
    p4.title = "Abbeel & Ng Fig. 4: value / expert value (mean of " + std::to_string(fig4_runs) + " worlds, s.e. bars)";
    p4.x_label = "number of expert trajectories m";
    p4.y_label = "value ratio";
    p4.log_x = true;
    p4.y_min = 0.0;
    p4.y_max = 1.05;
    p4.legend_below = true;  // every corner of the axes has curves in it
    const char* labels[5] = {"IRL, all features (projection + mixing)", "IRL, only the non-zero weight features",
                             "mimic the expert", "macro-cell majority", "macro-cell stochastic"};
    const uint32_t colors[5] = {0x1f77b4, 0x17becf, 0x2ca02c, 0xd62728, 0x9467bd};
    for (int k = 0; k < 5; ++k) {
      PlotSeries ser{labels[k], colors[k], {}, {}};
      for (const auto& row : fig4_json) {
        ser.x.push_back(row["trajectories"].get<double>());
        ser.y.push_back(row[kFig4Keys[k]].get<double>());
        ser.error.push_back(row[std::string(kFig4Keys[k]) + "_se"].get<double>());
      }
      p4.series.push_back(ser);
    }
    Check(WritePlotPng((dir / "fig4.png").string(), p4));
  }
  Json summary{{"experiment", "abbeel-ng"},
               {"size", size},
               {"macro", p.macro},
               {"runs", runs},
               {"fig4_runs", fig4_runs},
               {"iterations", iterations},
               {"seed", p.seed},
               {"scaled", true},
               {"expert", "policy iteration, ties within 1e-10 of the value scale to the lowest action"},
               {"projection_clamp", p.clamp},
               {"seconds", seconds},
               {"fig3", fig3_json},
               {"fig4", fig4_json}};
  // every CSV atomically (engine::WriteFileAtomic), after the figures: a failed write keeps the
  // old file and names the reason
  const auto [fig3_csv, fig4_csv] = RowsCsv(fig3_rows, fig4_rows);
  for (const auto& [name, text] : {std::pair{"fig3_distance.csv", fig3_csv}, {"fig4_value_ratio.csv", fig4_csv},
                                   {"fig3_mean.csv", fig3_mean.str()}, {"fig4_mean.csv", fig4_mean.str()}})
    Check(engine::WriteFileAtomic((dir / name).string(), text));
  Check(engine::SaveJson((dir / "summary.json").string(), summary));
  out << engine::DumpJson(summary) << "\n";
}

constexpr const char* kSweepName = "reproduce abbeel-ng";

int ReproduceAbbeelNg(const Args& a, std::ostream& out, std::ostream& err) {
  if (a.Positional().size() != 1 || a.Positional()[0] != "abbeel-ng")
    throw CommandError{"reproduce needs an experiment: apprentice reproduce abbeel-ng [options]", 2};
  Params p;
  p.size = static_cast<int>(Unwrap(a.GetInt("size", 4, gw::kMaxSquareSide)));
  p.macro = static_cast<int>(Unwrap(a.GetInt("macro", 1, p.size)));
  p.runs = static_cast<int>(Unwrap(a.GetInt("runs", 0, 1000)));
  p.iterations = static_cast<int>(Unwrap(a.GetInt("iterations", 1, 1000)));
  p.seed = static_cast<uint64_t>(Unwrap(a.GetInt("seed", 0, INT64_MAX)));
  if (a.Get("trajectories") != "none") p.counts = ParseList(a.Get("trajectories"), "trajectories");
  p.fig4_runs = static_cast<int>(Unwrap(a.GetInt("fig4-runs", 1, 1000)));
  const std::string clamp_text = a.Get("clamp");
  if (clamp_text != "on" && clamp_text != "off") throw CommandError{"--clamp must be on or off (got \"" + clamp_text + "\")", 2};
  p.clamp = clamp_text == "on";
  const bool sharded = a.Has("shard");
  const ShardSpec shard = sharded ? ParseShard(a.Get("shard")) : ShardSpec{};
  const std::filesystem::path dir = a.Get("out");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw CommandError{dir.string() + ": cannot create the folder (" + ec.message() + ")"};
  // a shard killed half-way must not leave an earlier run's manifest beside its new rows
  if (sharded) std::filesystem::remove(dir / kShardManifest, ec);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Fig3Row> fig3;
  std::vector<Fig4Row> fig4;
  for (int run : shard.Items(p.Items())) RunWorld(p, run, fig3, fig4, err);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!sharded) {
    WriteResults(p, fig3, fig4, seconds, dir, out);
    return 0;
  }
  // a shard: its worlds' rows and the manifest; `apprentice merge` writes the means and figures
  const auto [fig3_csv, fig4_csv] = RowsCsv(fig3, fig4);
  Check(engine::WriteFileAtomic((dir / "fig3_distance.csv").string(), fig3_csv));
  Check(engine::WriteFileAtomic((dir / "fig4_value_ratio.csv").string(), fig4_csv));
  WriteShardManifest(dir.string(), kSweepName, p.ToJson(), p.Items(), shard,
                     {"fig3_distance.csv", "fig4_value_ratio.csv"}, seconds);
  out << engine::DumpJson(Json{{"shard", shard.Text()}, {"items", shard.Items(p.Items())}, {"out", dir.string()}})
      << "\n";
  return 0;
}

// `apprentice merge` for this sweep: the shards' rows, checked against their items, in run order
void MergeAbbeelNg(const std::vector<ShardInput>& shards, const std::string& out_dir, std::ostream& out,
                   std::ostream& err) {
  Params p;
  try {
    p = Params::FromJson(shards.front().arguments);
  } catch (const Json::exception& e) {
    throw CommandError{shards.front().dir + "/" + kShardManifest + ": sweep.arguments: " + e.what()};
  }
  std::map<int, std::pair<std::vector<Fig3Row>, std::vector<Fig4Row>>> by_run;  // ordered by run
  double seconds = 0.0;
  for (const ShardInput& s : shards) {
    seconds += s.seconds;
    auto owned = [&](const CsvTable& t, const CsvTable::Row& row) {
      const int run = t.Integer(row, t.header[0] == "run" ? 0 : 1);
      if (!s.Owns(run) || run >= s.item_count)
        throw CommandError{t.path + ":" + std::to_string(row.line) + ": run " + std::to_string(run) +
                           " is not one of shard " + s.shard.Text() + "'s worlds"};
      return run;
    };
    const auto dir = std::filesystem::path(s.dir);
    const CsvTable t3 = CsvTable::Read((dir / "fig3_distance.csv").string(), kFig3Header);
    for (const auto& row : t3.rows)
      by_run[owned(t3, row)].first.push_back(
          {row.fields[0], owned(t3, row), t3.Integer(row, 2), t3.Number(row, 3), t3.Number(row, 4), t3.Number(row, 5)});
    const CsvTable t4 = CsvTable::Read((dir / "fig4_value_ratio.csv").string(), kFig4Header);
    for (const auto& row : t4.rows)
      by_run[owned(t4, row)].second.push_back({owned(t4, row), t4.Integer(row, 1), row.fields[2], t4.Number(row, 3)});
  }
  std::vector<Fig3Row> fig3;
  std::vector<Fig4Row> fig4;
  for (auto& [run, rows] : by_run) {
    fig3.insert(fig3.end(), rows.first.begin(), rows.first.end());
    fig4.insert(fig4.end(), rows.second.begin(), rows.second.end());
  }
  for (int run = 0; run < p.Items(); ++run)  // a shard that stopped early leaves a world without rows
    if (!by_run.count(run)) throw CommandError{"no rows for world " + std::to_string(run) + " in its shard's CSV files"};
  err << "merge: " << fig3.size() << " Fig. 3 rows, " << fig4.size() << " Fig. 4 rows\n";
  WriteResults(p, fig3, fig4, seconds, out_dir, out);
}

}  // namespace

void AddReproduceCommand(std::map<std::string, Command>& commands) {
  commands.emplace(
      "reproduce",
      Command{CommandSpec("apprentice reproduce abbeel-ng [--size N --macro M --runs R --iterations K "
                          "--trajectories LIST --fig4-runs R4 --clamp on|off] --out DIR",
                          "Reproduces Abbeel & Ng 2004 §4.1: Fig. 3 (distance to the expert's feature "
                          "expectations against iterations, exact mu_E, max-margin and projection: t(i) and "
                          "the mixed policy's distance) and Fig. 4 (learned value / expert value against the "
                          "number of demonstrations: IRL on all features and on the non-zero weight features "
                          "only, the mimic and per-macro-cell baselines). The expert is solved exactly "
                          "(policy iteration, ties within 1e-10 of the value scale). Writes CSV files (means "
                          "with standard errors) and summary.json to DIR; mu scaled by (1 - gamma).",
                          {{"size", "N", "cells per side", "128"},
                           {"macro", "M", "macro-cell side", "16"},
                           {"runs", "R", "random worlds for Fig. 3 (the paper: 40; 0 = Fig. 4 only)", "5"},
                           {"iterations", "K", "iterations per run (the paper: 30)", "30"},
                           {"trajectories", "LIST", "Fig. 4 demonstration counts, or none", "1,3,10,30,100,300,1000"},
                           {"fig4-runs", "R4", "random worlds for Fig. 4 (the paper: 20)", "3"},
                           {"clamp", "on|off", "projection: clamp its step c to [0, 1] (the paper does not)", "off"},
                           {"seed", "S", "first world seed", "0"},
                           {"shard", "K/N", "run only the worlds i with i mod N = K-1 and write their rows and "
                            "shard.json; `apprentice merge` combines the N folders (docs/sweeps.md)", ""},
                           {"out", "DIR", "output folder", "", true}}),
              ReproduceAbbeelNg});
  AddMergeCommand(commands, {{kSweepName, MergeAbbeelNg}});
}

}  // namespace apprentice::cli
