#include "tasks/highway/commands.h"

#include <cstdio>

#include "engine/json_io.h"
#include "tasks/highway/drivers.h"
#include "tasks/highway/learning.h"
#include "tasks/highway/mdp.h"

namespace apprentice::tasks::highway {
namespace {

using namespace batch;  // Args, Command, CommandError, Unwrap, Check, IntArg
using engine::Json;

Json FeatureJson(const Eigen::VectorXd& v) {
  Json j = Json::object();
  for (int k = 0; k < kNumFeatures; ++k) j[FeatureNames()[static_cast<size_t>(k)]] = v[k];
  return j;
}

std::string DemoFile(const std::string& dir, const std::string& style) { return dir + "/demos-" + style + ".json"; }

int RecordCommand(const Args& args, std::ostream& out, std::ostream& err) {
  const std::string dir = args.Get("assets");
  const Road road = Unwrap(LoadRoad(dir + "/" + args.Get("road") + ".json"));
  Json written = Json::array();
  for (const std::string& style : StyleNames()) {
    const Demonstration demo = Unwrap(RecordStyle(style, road));
    const std::string path = DemoFile(dir, style);
    Check(SaveDemonstrations(path, {demo}, road.name));
    const Eigen::VectorXd mu = EmpiricalMu({demo});
    char line[200];
    std::snprintf(line, sizeof line, "%-17s %zu samples, %d collisions, μ collision %.4f, right %.4f, middle %.4f\n",
                  style.c_str(), demo.actions.size(), Drive(demo).collisions, mu[kCollisionFeature], mu[3], mu[2]);
    err << line;
    written.push_back(path);
  }
  out << engine::FormatJson(Json{{"format", "apprentice.report"}, {"version", 1}, {"written", written}}) << "\n";
  return 0;
}

// Table 1's columns: collision, then the five lanes
constexpr int kTableFeatures[] = {kCollisionFeature, 0, 1, 2, 3, 4};

std::string TableText(const std::vector<TableRow>& rows) {
  std::string s = "| style | | collision | off-road left | left | middle | right | off-road right |\n|---|---|---|---|---|---|---|---|\n";
  char buf[64];
  for (const TableRow& r : rows) {
    const std::pair<const char*, const Eigen::VectorXd*> lines[] = {
        {"μ̂_E", &r.mu_expert}, {"μ(π̃)", &r.mu_learned}, {"w̃", &r.weights}};
    for (const auto& [name, v] : lines) {
      s += "| " + std::string(name == lines[0].first ? StyleLabel(r.style) : "") + " | " + name + " |";
      for (int k : kTableFeatures) {
        std::snprintf(buf, sizeof buf, name == lines[2].first ? " %+.4f |" : " %.4f |", (*v)[k]);
        s += buf;
      }
      s += "\n";
    }
  }
  return s;
}

int TableCommand(const Args& args, std::ostream& out, std::ostream& err) {
  const std::string dir = args.Get("assets");
  const Road road = Unwrap(LoadRoad(dir + "/" + args.Get("road") + ".json"));
  const int iterations = static_cast<int>(IntArg(args, "iterations", 1, 10000));
  const std::string learner = args.Get("learner");
  auto mdp = std::make_shared<const engine::TabularMdp>(Unwrap(BuildHighwayMdp(road.traffic)));
  std::vector<TableRow> rows;
  Json styles = Json::array();
  // the five styles' shipped demonstrations, or one file's (a keyboard drive: one row named by its driver)
  std::vector<std::pair<std::string, std::string>> sources;  // (row, file)
  if (args.Has("demos")) {
    const std::string path = args.Get("demos");
    const std::vector<Demonstration> demos = Unwrap(LoadDemonstrations(path));
    if (demos.empty()) throw CommandError{path + ": no demonstrations"};
    sources.emplace_back(demos.front().driver, path);
  } else {
    for (const std::string& style : StyleNames()) sources.emplace_back(style, DemoFile(dir, style));
  }
  for (const auto& [style, path] : sources) {
    const std::vector<Demonstration> demos = Unwrap(LoadDemonstrations(path));
    if (demos.empty()) throw CommandError{path + ": no demonstrations"};
    const TableRow r = Unwrap(TableRowFor(style, road, demos, mdp, learner, iterations));
    char line[200];
    std::snprintf(line, sizeof line, "%-17s %d records, π̃ = π(%d), ‖μ̂_E − μ(π̃)‖ = %.4f, collisions %d / %d / %d unseen, %.2f s\n",
                  style.c_str(), r.iterations, r.chosen, r.distance, r.demo_collisions, r.learned_collisions,
                  r.unseen_collisions, r.seconds);
    err << line;
    styles.push_back(Json{{"style", style},
                          {"demonstrations", path},
                          {"records", r.iterations},
                          {"chosen_policy", r.chosen},
                          {"distance_mdp", r.distance},
                          {"seconds", r.seconds},
                          {"collisions", Json{{"demonstration", r.demo_collisions},
                                              {"learned_same_traffic", r.learned_collisions},
                                              {"learned_unseen_traffic", r.unseen_collisions}}},
                          {"mu_expert", FeatureJson(r.mu_expert)},
                          {"mu_learned_simulated", FeatureJson(r.mu_learned)},
                          {"mu_learned_mdp", FeatureJson(r.mu_learned_mdp)},
                          {"mu_learned_unseen", FeatureJson(r.mu_unseen)},
                          {"weights", FeatureJson(r.weights)}});
    rows.push_back(r);
  }
  err << TableText(rows);
  out << engine::FormatJson(Json{{"format", "apprentice.report"},
                                 {"version", 1},
                                 {"task", "highway"},
                                 {"learner", learner},
                                 {"iterations", iterations},
                                 {"gamma", kGamma},
                                 {"scaled", true},
                                 {"styles", styles}})
      << "\n";
  return 0;
}

}  // namespace

std::vector<batch::TaskCommand> BatchCommands() {
  using batch::Command;
  using batch::CommandSpec;
  std::vector<batch::TaskCommand> commands;
  commands.push_back(batch::TaskCommand{
      "highway-record", "drive the five scripted styles' demonstrations on a road",
      Command{CommandSpec("apprentice highway-record [--assets DIR] [--road NAME]",
                          "Drives each of the five driving styles (nice, nasty, right-lane nice, right-lane "
                          "nasty, middle lane) in DIR/NAME.json's training traffic for its demonstration "
                          "length and writes DIR/demos-<style>.json.",
                          {{"assets", "DIR", "folder of the highway presets", "assets/highway"},
                           {"road", "NAME", "the road", "training"}}),
              RecordCommand}});
  commands.push_back(batch::TaskCommand{
      "highway-table", "Abbeel & Ng 2004 Table 1: learn each style, report μ̂_E, μ(π̃) and w̃",
      Command{CommandSpec("apprentice highway-table [--assets DIR] [--road NAME] [--learner ID] [--iterations N] [--demos FILE]",
                          "Learns each style from DIR/demos-<style>.json (or FILE's demonstrations only: one row, "
                          "named by the first one's driver, e.g. a keyboard drive) on the road's discretised MDP, picks "
                          "π̃ (the policy whose μ is closest to μ̂_E), simulates it in the demonstration's "
                          "traffic and in the road's test traffic, and reports Table 1 (markdown on stderr, "
                          "JSON on stdout). μ is discounted (γ = 0.99) and scaled by (1−γ).",
                          {{"assets", "DIR", "folder of the highway presets", "assets/highway"},
                           {"road", "NAME", "the road", "training"},
                           {"learner", "ID", "projection, max-margin, mmp, maxent, maxcausalent", "projection"},
                           {"iterations", "N", "learner iterations", "30"},
                           {"demos", "FILE", "learn from these demonstrations instead of the five styles'"}}),
              TableCommand}});
  return commands;
}

}  // namespace apprentice::tasks::highway
