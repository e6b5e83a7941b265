#include "tasks/terrain/commands.h"

#include <chrono>
#include <cstdio>
#include <sstream>

#include "engine/json_io.h"
#include "tasks/terrain/hal.h"
#include "tasks/terrain/presets.h"

namespace apprentice::tasks::terrain {
namespace {

using namespace batch;  // Args, Command, CommandError, Unwrap, Check, IntArg, DoubleArg

using engine::Json;
namespace tr = ::apprentice::tasks::terrain;

Json WeightsJson(const Eigen::VectorXd& w) {
  Json j = Json::object();
  for (int k = 0; k < tr::kNumWeights; ++k) j[tr::FeatureNames()[static_cast<size_t>(k)]] = std::round(w[k] * 1e6) / 1e6;
  return j;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

Result<tr::HeightMap> LoadAny(const std::string& path) {
  if (EndsWith(path, ".png")) return tr::ImportPng(path);
  return tr::LoadTerrain(path);
}

tr::Protocol ProtocolArg(const Args& args) {
  const std::string name = args.Get("protocol");
  if (auto p = tr::ParseProtocol(name)) return *p;
  throw CommandError{"--protocol: '" + name + "' is not one of lecture, worst-labels", 2};
}

tr::HalVariant ParseVariant(const std::string& s) {
  for (tr::HalVariant v : {tr::HalVariant::kHierarchical, tr::HalVariant::kFootstepsOnly, tr::HalVariant::kBodyOnly,
                           tr::HalVariant::kFlat})
    if (s == tr::VariantName(v)) return v;
  throw CommandError{"--variant: '" + s + "' is not one of hierarchical, footsteps-only, body-only, flat", 2};
}

int Generate(const Args& args, std::ostream& out, std::ostream& err) {
  const std::string dir = args.Get("out");
  const auto written = Unwrap(tr::WritePresets(dir));
  for (const std::string& p : written) err << "wrote " << p << "\n";
  out << engine::FormatJson(Json{{"format", "apprentice.report"}, {"version", 1}, {"written", written}}) << "\n";
  return 0;
}

int Learn(const Args& args, std::ostream& out, std::ostream& err) {
  const std::string dir = args.Get("assets");
  const tr::HalVariant variant = ParseVariant(args.Get("variant"));
  const int iterations = static_cast<int>(IntArg(args, "iterations", 1, 100000));
  const std::string board = tr::TrainingBoardOf(ProtocolArg(args));
  const tr::TerrainModel model = tr::TerrainModel::Build(Unwrap(LoadAny(args.Get("terrain").empty() ? dir + "/" + board + ".json" : args.Get("terrain"))));
  const std::string demo_path = args.Get("demo").empty() ? dir + "/" + tr::DemonstrationFileOf(board) : args.Get("demo");
  const tr::Demonstration demo = Unwrap(tr::LoadDemonstration(demo_path, model.map));
  Json records = Json::array();
  Eigen::VectorXd w = tr::FlatWeights();
  if (variant != tr::HalVariant::kFlat) {
    tr::HalOptions o = tr::HalOptions::For(variant);
    o.iterations = iterations;
    auto learner = Unwrap(tr::HalLearner::Create(Unwrap(tr::BuildProblem(model, demo, o.path_loss)), o));
    Check(learners::RunToCompletion(*learner, std::stop_token{}, [&](const learners::IterationRecord& r) {
      Json extras = Json::object();
      for (const auto& [k, v] : r.extras) extras[k] = v;
      records.push_back(Json{{"iteration", r.iteration}, {"hinge", r.objective}, {"extras", extras}});
      if (r.iteration % 25 == 0 || r.iteration == 1)
        err << "iteration " << r.iteration << ": hinge " << r.objective << "  body " << r.Extra("body_hinge") << "  footsteps "
            << r.Extra("footstep_hinge") << " (" << r.Extra("footstep_violations") << " labels violated)\n";
    }));
    w = learner->BestWeights();
  }
  Json doc{{"format", "apprentice.weights"}, {"version", 1}, {"task", "terrain"},
           {"variant", tr::VariantName(variant)}, {"weights", std::vector<double>(w.data(), w.data() + w.size())},
           {"named", WeightsJson(w)}, {"history", records}};
  if (args.Has("out")) {
    Check(engine::SaveJson(args.Get("out"), doc));
    err << "wrote " << args.Get("out") << "\n";
  }
  out << engine::FormatJson(doc) << "\n";
  return 0;
}

std::string Percent(int a, int b) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%d/%d (%.0f%%)", a, b, b > 0 ? 100.0 * a / b : 0.0);
  return buf;
}

// One row of the table summed over the runs, and how many runs crossed all of their pairs.
struct SummedRow {
  tr::EvaluationRow sum;
  int runs_all_crossed = 0;
};

int Evaluate(const Args& args, std::ostream& out, std::ostream& err) {
  const std::string dir = args.Get("assets");
  const tr::Protocol protocol = ProtocolArg(args);
  tr::EvaluationOptions options;
  options.iterations = static_cast<int>(IntArg(args, "iterations", 1, 100000));
  options.body_weight = DoubleArg(args, "body-weight");
  options.footstep_weight = DoubleArg(args, "footstep-weight");
  for (double c : {options.body_weight, options.footstep_weight})
    if (!(c >= 0 && c <= 1e6)) throw CommandError{"--body-weight and --footstep-weight are in [0, 1e6]", 2};
  if (options.body_weight + options.footstep_weight <= 0)
    throw CommandError{"--body-weight and --footstep-weight cannot both be 0", 2};
  const int seeds = static_cast<int>(IntArg(args, "seeds", 1, 1000));
  options.explain_falls = args.Has("explain-falls");
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<tr::TerrainModel> tests;
  for (const std::string& name : tr::TestPresetNames()) tests.push_back(tr::TerrainModel::Build(Unwrap(tr::LoadTerrain(dir + "/" + name + ".json"))));
  std::vector<const tr::TerrainModel*> ptrs;
  for (const auto& t : tests) ptrs.push_back(&t);
  const std::string board = tr::TrainingBoardOf(protocol);
  std::vector<SummedRow> summed;
  Json runs = Json::array();
  for (int seed = 1; seed <= seeds; ++seed) {
    // run 1: the shipped board and demonstration (DIR); run k: a board and a teacher drawn with seed k
    tr::HeightMap map = seed == 1 ? Unwrap(tr::LoadTerrain(dir + "/" + board + ".json")) : Unwrap(tr::MakeTrainingBoard(protocol, static_cast<uint64_t>(seed)));
    const tr::TerrainModel training = tr::TerrainModel::Build(std::move(map));
    const tr::Demonstration demo = seed == 1 ? Unwrap(tr::LoadDemonstration(dir + "/" + tr::DemonstrationFileOf(board), training.map))
                                             : Unwrap(tr::MakeTrainingDemonstration(protocol, training.map, static_cast<uint64_t>(seed)));
    const tr::EvaluationReport report = Unwrap(tr::EvaluateVariants(training, demo, ptrs, options));
    Json rows = Json::array();
    summed.resize(report.rows.size());
    for (size_t k = 0; k < report.rows.size(); ++k) {
      const tr::EvaluationRow& r = report.rows[k];
      rows.push_back(Json{{"terrain", r.terrain}, {"variant", r.variant}, {"crossings", r.crossings}, {"successes", r.successes},
                          {"bad_footholds", r.bad_footholds}, {"falls", r.falls}, {"steps", r.steps}});
      tr::EvaluationRow& s = summed[k].sum;
      s.terrain = r.terrain, s.variant = r.variant;
      s.crossings += r.crossings, s.successes += r.successes, s.bad_footholds += r.bad_footholds, s.falls += r.falls, s.steps += r.steps;
      summed[k].runs_all_crossed += r.successes == r.crossings ? 1 : 0;
    }
    Json weights = Json::object();
    for (const auto& [name, w] : report.weights) weights[name] = WeightsJson(w);
    Json run{{"seed", seed}, {"labels", demo.labels.size()}, {"rows", rows}, {"weights", weights}};
    if (options.explain_falls) {
      Json falls = Json::array();
      for (const tr::ExplainedFall& f : report.falls) {
        Json why{{"terrain", f.terrain}, {"variant", f.variant}, {"pair", f.pair}, {"step", f.why.step},
                 {"leg", tr::LegName(f.why.leg)}, {"chosen", {f.why.chosen.i, f.why.chosen.j}},
                 {"chosen_cost", f.why.chosen_cost}};
        if (f.why.has_good) {
          why["best_accepted"] = {f.why.best_good.i, f.why.best_good.j};
          why["best_accepted_cost"] = f.why.good_cost;
          Json parts = Json::object();
          for (const auto& [feature, part] : f.why.contributions) parts[feature] = std::round(part * 1e4) / 1e4;
          why["difference_by_feature"] = parts;
        }
        falls.push_back(why);
      }
      run["falls"] = falls;
    }
    runs.push_back(run);
    if (seeds > 1) err << "run " << seed << " of " << seeds << " done\n";
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Json rows = Json::array();
  std::ostringstream md;
  md << "| terrain | variant | crossed | bad footholds | falls | steps | runs that crossed 5/5 |\n|---|---|---|---|---|---|---|\n";
  for (const SummedRow& row : summed) {
    const tr::EvaluationRow& r = row.sum;
    rows.push_back(Json{{"terrain", r.terrain}, {"variant", r.variant}, {"crossings", r.crossings},
                        {"successes", r.successes}, {"success_rate", r.crossings ? double(r.successes) / r.crossings : 0.0},
                        {"bad_footholds", r.bad_footholds}, {"falls", r.falls}, {"steps", r.steps},
                        {"runs_all_crossed", row.runs_all_crossed}});
    md << "| " << r.terrain << " | " << r.variant << " | " << Percent(r.successes, r.crossings) << " | " << r.bad_footholds
       << " | " << r.falls << " | " << r.steps << " | " << row.runs_all_crossed << "/" << seeds << " |\n";
  }
  err << "protocol " << tr::ProtocolName(protocol) << ", " << seeds << (seeds == 1 ? " run" : " runs") << " (seeds 1.."
      << seeds << "), " << options.iterations << " iterations, hierarchical C_b " << options.body_weight << " C_f "
      << options.footstep_weight << "; sums over the runs:\n"
      << md.str() << "(" << seconds << " s)\n";
  out << engine::FormatJson(Json{{"format", "apprentice.report"}, {"version", 1}, {"task", "terrain"},
                                 {"protocol", tr::ProtocolName(protocol)}, {"seeds", seeds},
                                 {"iterations", options.iterations}, {"body_weight", options.body_weight},
                                 {"footstep_weight", options.footstep_weight}, {"rows", rows}, {"runs", runs},
                                 {"markdown", md.str()}})
      << "\n";
  return 0;
}

int Convert(const Args& args, std::ostream& out, std::ostream& err) {
  const std::string in = args.Get("in"), to = args.Get("out");
  if (in.empty() || to.empty()) throw CommandError{"--in and --out are required", 2};
  const tr::HeightMap map = Unwrap(LoadAny(in));
  Check(EndsWith(to, ".png") ? tr::ExportPng(to, map) : tr::SaveTerrain(to, map));
  const auto [lo, hi] = map.Range();
  err << "wrote " << to << "\n";
  out << engine::FormatJson(Json{{"format", "apprentice.report"}, {"version", 1}, {"written", to}, {"width", map.width},
                                 {"height", map.height}, {"cell_size", map.cell_size}, {"min_height", lo}, {"max_height", hi}})
      << "\n";
  return 0;
}

}  // namespace

std::vector<batch::TaskCommand> BatchCommands() {
  using batch::Command;
  using batch::CommandSpec;
  std::vector<batch::TaskCommand> commands;
  commands.push_back(batch::TaskCommand{
      "terrain-generate", "write the terrain presets and the training demonstrations",
      Command{CommandSpec("apprentice terrain-generate [--out DIR]",
                          "Writes the terrain presets (the two training boards, the test terrains) and "
                          "each training board's demonstration (the hidden teacher's body path and 20 "
                          "footstep labels) into DIR, deterministically.",
                          {{"out", "DIR", "output folder", "assets/terrain"}}),
              Generate}});
  commands.push_back(batch::TaskCommand{
      "terrain-learn", "hierarchical apprenticeship learning on one terrain",
      Command{CommandSpec("apprentice terrain-learn [--assets DIR] [--protocol P] [--terrain FILE] [--demo FILE] "
                          "[--variant V] [--iterations N] [--out FILE]",
                          "Hierarchical apprenticeship learning on a terrain from a body path and footstep "
                          "labels; prints the weights and the hinge history as JSON.",
                          {{"assets", "DIR", "folder of the terrain presets", "assets/terrain"},
                           {"protocol", "P", "lecture (board training-lecture) or worst-labels (board training): "
                                             "the default terrain and demonstration", "lecture"},
                           {"terrain", "FILE", "terrain (.json or 16-bit .png); default DIR/<board>.json"},
                           {"demo", "FILE", "demonstration; default DIR/<board>-demo.json"},
                           {"variant", "V", "hierarchical, footsteps-only, body-only or flat", "hierarchical"},
                           {"iterations", "N", "subgradient iterations", "150"},
                           {"out", "FILE", "also save the weights file here"}}),
              Learn}});
  commands.push_back(batch::TaskCommand{
      "terrain-evaluate", "learn the four variants and cross every test terrain with each",
      Command{CommandSpec("apprentice terrain-evaluate [--assets DIR] [--protocol P] [--seeds N] [--iterations N] "
                          "[--body-weight C] [--footstep-weight C] [--explain-falls]",
                          "Learns the four variants (hierarchical, footsteps-only, body-only, flat) on the "
                          "protocol's training board and crosses every test terrain at five start/goal pairs with "
                          "each, for N runs: run 1 on the shipped board and demonstration, run k on a board and a "
                          "teacher drawn with seed k; prints JSON (with the markdown table of the sums) on stdout "
                          "and the table on stderr (docs/terrain.md).",
                          {{"assets", "DIR", "folder of the terrain presets", "assets/terrain"},
                           {"protocol", "P", "lecture (labels at fixed spacing along a straight walk, a simple "
                                             "board) or worst-labels (labels at the worst nominal footholds of "
                                             "the body path, a busier board)", "lecture"},
                           {"seeds", "N", "runs (seeds 1..N)", "1"},
                           {"iterations", "N", "subgradient iterations per learned variant", "150"},
                           {"body-weight", "C", "C_b, the body level's weight in the hierarchical variant", "1"},
                           {"footstep-weight", "C", "C_f, the footstep level's weight in the hierarchical variant", "1"},
                           {"explain-falls", "", "for every fall: the hole's learned cost against the cheapest accepted "
                                                "foothold in reach, by feature (JSON runs[].falls)"}}),
              Evaluate}});
  commands.push_back(batch::TaskCommand{
      "terrain-convert", "convert a height map between terrain JSON and 16-bit PNG",
      Command{CommandSpec("apprentice terrain-convert --in FILE --out FILE",
                          "Converts a height map between terrain JSON and 16-bit grayscale PNG "
                          "(by extension); the PNG keeps the height range in a text chunk.",
                          {{"in", "FILE", "terrain .json or .png", "", true},
                           {"out", "FILE", "terrain .json or .png", "", true}}),
              Convert}});
  return commands;
}

}  // namespace apprentice::tasks::terrain
