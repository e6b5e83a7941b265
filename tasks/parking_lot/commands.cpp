#include "tasks/parking_lot/commands.h"

#include <cstdio>
#include <memory>

#include "engine/json_io.h"
#include "tasks/parking_lot/learning.h"
#include "tasks/parking_lot/style_grid.h"

namespace apprentice::tasks::parking {
namespace {

using namespace batch;  // Args, Command, CommandError, Unwrap, Check, IntArg, DoubleArg

using engine::Json;
namespace pk = ::apprentice::tasks::parking;

Json FeatureJson(const Eigen::VectorXd& v) {
  Json j = Json::object();
  for (int k = 0; k < pk::kNumFeatures; ++k) j[pk::FeatureNames()[static_cast<size_t>(k)]] = v[k];
  return j;
}

// the numbers the README compares: reverse share, cusps, clearance potential, misalignment
std::string Summary(const pk::FeatureMap& map, const Eigen::VectorXd& mu) {
  char buf[160];
  const double len = mu[pk::kLength] * map.scales().length;
  std::snprintf(buf, sizeof buf, "len %5.1f m  reverse %4.0f%%  cusps %3.1f  proximity %.4f  misalign %.4f  against-lane %.4f",
                len, len > 0 ? 100.0 * mu[pk::kReverseLength] / mu[pk::kLength] : 0.0, mu[pk::kCusps] * map.scales().cusps,
                mu[pk::kProximity], mu[pk::kMisalignment], mu[pk::kAgainstLane]);
  return buf;
}

// the demonstrations of a training lot: demos-<style>.json for "training", else
// demos-<style>-<lot>.json
std::string DemoFile(const std::string& dir, const std::string& lot, const std::string& style) {
  return dir + "/demos-" + style + (lot == "training" ? std::string() : "-" + lot) + ".json";
}

// --planner and --expansions into planner options
void PlannerArgs(const Args& args, pk::PlannerOptions* opt) {
  Result<pk::PlannerAlgorithm> algo = pk::ParsePlannerAlgorithm(args.Get("planner"));
  if (!algo) throw CommandError{algo.error().message, 2};
  opt->algorithm = *algo;
  opt->lattice.expansions = static_cast<int>(IntArg(args, "expansions", 1, 100000000));
}

// a lot and its checked demonstrations; any problem is one line naming the element
std::vector<pk::Demonstration> LoadCheckedDemos(const std::string& path, const pk::LotPlanner& planner) {
  auto demos = Unwrap(pk::LoadDemonstrations(path, planner.lot()));
  if (Status st = pk::ValidateDemonstrations(planner.checker(), demos); !st)
    throw CommandError{path + ": " + st.error().message};
  return demos;
}

int Record(const Args& args, std::ostream& out, std::ostream& err) {
  const std::string dir = args.Get("assets");
  const std::string lot_name = args.Get("lot");
  const pk::Lot lot = Unwrap(pk::LoadLot(dir + "/" + lot_name + ".json"));
  const pk::LotPlanner planner(lot);
  const double margin = DoubleArg(args, "margin");
  if (!(margin >= 0 && margin < 1)) throw CommandError{"--margin must be in [0, 1) m", 2};
  const pk::LotPlanner planning(pk::WithCarMargin(lot, margin));
  pk::PlannerOptions opt;
  opt.iterations = static_cast<int>(IntArg(args, "iterations", 1, 1000000));
  PlannerArgs(args, &opt);
  opt.lattice.steers = static_cast<int>(IntArg(args, "steers", 3, 15));
  opt.either_end = true;  // as the style experiment plans: a spot may be parked rear first
  Json written = Json::array();
  for (const std::string& style : pk::StyleNames()) {
    const auto demos = Unwrap(pk::RecordStyle(margin > 0 ? planning : planner, style, opt, &lot));
    const std::string path = DemoFile(dir, lot_name, style);
    Check(pk::SaveDemonstrations(path, lot.name, demos));
    for (const auto& d : demos)
      err << style << " goal " << d.goal << ": " << d.samples.size() << " samples, reached " << d.reached_goal
          << ", collided " << d.Collided() << ", " << Summary(planner.features(), planner.features().Compute(d.ToPath()))
          << "\n";
    written.push_back(path);
  }
  out << engine::FormatJson(Json{{"format", "apprentice.report"}, {"version", 1}, {"written", written}}) << "\n";
  return 0;
}

int Learn(const Args& args, std::ostream& out, std::ostream& err) {
  const std::string dir = args.Get("assets");
  const pk::Lot training_lot = Unwrap(pk::LoadLot(dir + "/training.json"));
  const pk::LotPlanner training(training_lot);
  std::vector<std::unique_ptr<pk::LotPlanner>> tests;
  std::vector<const pk::LotPlanner*> test_ptrs;
  for (const char* name : {"test-behind", "test-aisle", "test-angled"}) {
    tests.push_back(std::make_unique<pk::LotPlanner>(Unwrap(pk::LoadLot(dir + "/" + name + ".json"))));
    test_ptrs.push_back(tests.back().get());
  }
  pk::StyleExperimentOptions opt;
  const std::string algo = args.Get("algo");
  if (algo != "projection" && algo != "mmp")
    throw CommandError{"unknown learner \"" + algo + "\" (projection or mmp)", 2};
  opt.learner = algo == "mmp" ? pk::StyleLearner::kMmp : pk::StyleLearner::kProjection;
  opt.learner_iterations = static_cast<int>(IntArg(args, "iterations", 1, 1000));
  opt.learn_planner.iterations = static_cast<int>(IntArg(args, "plan-iterations", 1, 1000000));
  opt.test_planner.iterations = static_cast<int>(IntArg(args, "test-iterations", 1, 1000000));
  PlannerArgs(args, &opt.learn_planner);
  PlannerArgs(args, &opt.test_planner);
  // MMP: the second training lot too
  std::unique_ptr<pk::LotPlanner> training2;
  if (opt.learner == pk::StyleLearner::kMmp)
    training2 = std::make_unique<pk::LotPlanner>(Unwrap(pk::LoadLot(dir + "/training-2.json")));
  Json styles = Json::array();
  for (const std::string& style : pk::StyleNames()) {
    const auto demos = LoadCheckedDemos(DemoFile(dir, "training", style), training);
    pk::StyleReport r;
    if (opt.learner == pk::StyleLearner::kMmp) {
      std::vector<pk::TrainingLot> lots{{&training, demos},
                                        {training2.get(), LoadCheckedDemos(DemoFile(dir, "training-2", style), *training2)}};
      r = Unwrap(pk::LearnStyleMmp(lots, style, test_ptrs, opt));
    } else {
      r = Unwrap(pk::LearnStyle(training, style, demos, test_ptrs, opt));
    }
    err << "== " << style << " (" << algo << ", " << pk::PlannerAlgorithmName(opt.learn_planner.algorithm) << "): "
        << r.iterations << " iterations, " << r.seconds << " s, |mu_E - mu| = " << r.distance
        << "\n  demonstration (training): " << Summary(training.features(), r.mu_demo)
        << "\n  learned plan (training):  " << Summary(training.features(), r.mu_learned) << "\n";
    Json tests_json = Json::array();
    for (size_t t = 0; t < r.tests.size(); ++t) {
      const pk::TestLotPlan& tp = r.tests[t];
      const pk::FeatureMap& map = tests[t]->features();
      Json tj{{"lot", tp.lot}};
      if (tp.learned) {
        err << "  learned plan (" << tp.lot << "): " << Summary(map, tp.learned->mu) << "\n";
        tj["learned"] = FeatureJson(tp.learned->mu);
      } else {
        err << "  learned plan (" << tp.lot << "): " << tp.learned.error().message << "\n";
        tj["learned_error"] = tp.learned.error().message;
      }
      if (tp.expert) {
        err << "  style's own cost (" << tp.lot << "): " << Summary(map, tp.expert->mu) << "\n";
        tj["style_cost"] = FeatureJson(tp.expert->mu);
      }
      tests_json.push_back(tj);
    }
    styles.push_back(Json{{"style", style},
                          {"iterations", r.iterations},
                          {"seconds", r.seconds},
                          {"distance", r.distance},
                          {"mix_distance", r.mix_distance},
                          {"demonstration", FeatureJson(r.mu_demo)},
                          {"learned_training", FeatureJson(r.mu_learned)},
                          {"learned_weights", FeatureJson(r.weights)},
                          {"learned_cost", FeatureJson(r.cost)},
                          {"tests", tests_json}});
  }
  out << engine::FormatJson(Json{{"format", "apprentice.report"}, {"version", 1}, {"task", "parking_lot"},
                                 {"learner", algo}, {"planner", pk::PlannerAlgorithmName(opt.learn_planner.algorithm)},
                                 {"styles", styles}})
      << "\n";
  return 0;
}

// the style grid: each style learned by MMP across both training lots (or the initial weights),
// each test lot planned under it; a markdown table on stdout, the grid picture with --png
int Styles(const Args& args, std::ostream& out, std::ostream& err) {
  const std::string dir = args.Get("assets");
  const bool initial = args.Get("initial") == "true";
  std::vector<std::unique_ptr<pk::LotPlanner>> train, tests;
  for (const char* name : {"training", "training-2"})
    train.push_back(std::make_unique<pk::LotPlanner>(Unwrap(pk::LoadLot(dir + "/" + name + ".json"))));
  for (const char* name : {"test-behind", "test-aisle", "test-angled"})
    tests.push_back(std::make_unique<pk::LotPlanner>(Unwrap(pk::LoadLot(dir + "/" + name + ".json"))));
  std::vector<const pk::LotPlanner*> test_ptrs;
  for (const auto& t : tests) test_ptrs.push_back(t.get());
  pk::StyleExperimentOptions opt;
  opt.learner = pk::StyleLearner::kMmp;
  opt.learner_iterations = static_cast<int>(IntArg(args, "iterations", 1, 10000));
  opt.mmp_rate = DoubleArg(args, "rate");
  opt.mmp_loss = DoubleArg(args, "loss");
  if (!(opt.mmp_rate > 0) || !(opt.mmp_loss >= 0)) throw CommandError{"--rate must be > 0 and --loss >= 0", 2};
  opt.mmp_per_feature_steps = args.Has("per-feature-steps");
  PlannerArgs(args, &opt.learn_planner);
  opt.test_planner = opt.learn_planner;
  if (!args.Get("learn-expansions").empty())
    opt.learn_planner.lattice.expansions = static_cast<int>(IntArg(args, "learn-expansions", 1, 100000000));
  const Eigen::VectorXd w0 = pk::MmpFeasibleRewards(opt.mmp_loss)(Eigen::VectorXd::Zero(pk::kNumFeatures));
  out << "| style | weights | lot | length (m) | reverse | cusps | against-lane | min clearance (m) | parks |\n"
      << "|---|---|---|---|---|---|---|---|---|\n";
  std::vector<pk::StyleGridTile> tiles;
  std::vector<std::string> weight_lines;
  for (const std::string& style : pk::StyleNames()) {
    Eigen::VectorXd w = w0;
    if (!initial) {
      std::vector<pk::TrainingLot> lots;
      for (const auto& t : train)
        lots.push_back({t.get(), LoadCheckedDemos(DemoFile(dir, t->lot().name, style), *t)});
      const pk::StyleReport r = Unwrap(pk::LearnStyleMmp(lots, style, {}, opt));
      w = r.weights;
      err << style << ": " << r.iterations << " MMP steps, " << r.seconds << " s\n";
    }
    char wl[256];
    std::snprintf(wl, sizeof wl, "%s: w = (%.3f, %.3f, %.3f, %.3f, %.3f, %.3f, %.3f, %.3f)", style.c_str(), w[0], w[1],
                  w[2], w[3], w[4], w[5], w[6], w[7]);
    weight_lines.push_back(wl);
    const Eigen::VectorXd c = pk::CostFromReward(w);
    for (const auto& t : tests) {
      pk::ParkingLotPlanner planner(*t, opt.test_planner);
      const pk::PlannedBehaviour b = Unwrap(planner.PlanAll(c));
      pk::StyleGridTile tile;
      tile.lot = &t->lot();
      for (size_t g = 0; g < b.plans.size(); ++g) {
        const pk::PlanResult& p = b.plans[g];
        const pk::PathSummary s = pk::Summarise(t->features(), p.path, t->lot().goals[g].pose);
        char row[320];
        std::snprintf(row, sizeof row, "| %s | %s | %s | %.1f | %.0f %% | %d | %.2f | %.2f | %s |\n", style.c_str(),
                      initial ? "initial" : "learned", t->lot().name.c_str(), s.length, 100 * s.reverse_share, s.cusps,
                      s.against_share, s.min_clearance, s.rear_first ? "rear first" : "nose first");
        out << row;
        char cap[160];
        std::snprintf(cap, sizeof cap, "%.0f m, %.0f%% reverse, %.0f%% against", s.length, 100 * s.reverse_share,
                      100 * s.against_share);
        tile.caption = cap;
        tile.paths.push_back(p.path);
      }
      tiles.push_back(std::move(tile));
    }
  }
  out << "\n";
  for (const std::string& l : weight_lines) out << l << "  \n";
  if (!args.Get("png").empty()) {
    std::vector<std::string> cols;
    for (const auto& t : tests) cols.push_back(t->lot().name);
    const std::vector<std::string> rows{"nice", "sloppy", "reverse"};
    Check(pk::WriteStyleGridPng(args.Get("png"),
                                std::string("Three styles in lots never seen in training (") +
                                    (initial ? "initial weights" : "learned by MMP") + ")",
                                rows, cols, tiles));
    err << "wrote " << args.Get("png") << "\n";
  }
  return 0;
}

// a lot (and optionally demonstrations) checked the way the planner and the learners need them
int CheckLot(const Args& args, std::ostream& out, std::ostream& /*err*/) {
  if (args.Get("lot").empty()) throw CommandError{"--lot FILE is required", 2};
  const pk::Lot lot = Unwrap(pk::LoadLot(args.Get("lot")));
  const pk::LotPlanner planner(lot);
  pk::PlannerOptions opt;
  opt.iterations = static_cast<int>(IntArg(args, "iterations", 1, 1000000));
  PlannerArgs(args, &opt);
  // the demonstrations first, then every goal's reachability
  int demos = 0;
  if (!args.Get("demos").empty()) demos = static_cast<int>(LoadCheckedDemos(args.Get("demos"), planner).size());
  Eigen::VectorXd c = Eigen::VectorXd::Zero(pk::kNumFeatures);
  c[pk::kLength] = 1.0;
  Json goals = Json::array();
  for (int g = 0; g < static_cast<int>(lot.goals.size()); ++g) {
    opt.goal = g;
    const pk::PlanResult plan = Unwrap(planner.Plan(c, opt));
    if (plan.status != pk::PlanStatus::kOk) throw CommandError{args.Get("lot") + ": " + plan.message};
    goals.push_back(Json{{"goal", g}, {"name", lot.goals[static_cast<size_t>(g)].name},
                         {"length", plan.features[pk::kLength] * planner.features().scales().length}});
  }
  out << engine::FormatJson(Json{{"format", "apprentice.report"}, {"version", 1}, {"task", "parking_lot"},
                                 {"lot", lot.name}, {"goals", goals}, {"demonstrations", demos}})
      << "\n";
  return 0;
}

}  // namespace

std::vector<batch::TaskCommand> BatchCommands() {
  using batch::Command;
  using batch::CommandSpec;
  std::vector<batch::TaskCommand> commands;
  commands.push_back(batch::TaskCommand{
      "parking-record", "record the three styles' demonstrations by planning and driving a lot",
      Command{CommandSpec("apprentice parking-record [--assets DIR] [--lot NAME] [--margin M] [--iterations N] "
                          "[--planner P] [--expansions N] [--steers N]",
                          "Plans each goal of DIR/NAME.json under the three styles' costs, drives "
                          "the plans with the Box2D car and writes DIR/demos-<style>.json (NAME training) "
                          "or DIR/demos-<style>-NAME.json.",
                          {{"assets", "DIR", "folder of the parking-lot presets", "assets/parking_lot"},
                           {"lot", "NAME", "the training lot", "training"},
                           {"margin", "M", "plan with the car grown by M metres on every side", "0"},
                           {"steers", "N", "hybrid-A* curvatures per direction (odd)", "5"},
                           {"iterations", "N", "BIT* iterations per goal", "4000"},
                           {"planner", "P", "bitstar or hybrid-astar", "bitstar"},
                           {"expansions", "N", "hybrid-A* expansions per goal", "5000"}}),
              Record}});
  commands.push_back(batch::TaskCommand{
      "parking-check", "check a lot (and demonstrations) the way the planner and learners need them",
      Command{CommandSpec("apprentice parking-check --lot FILE [--demos FILE] [--planner P] [--iterations N] "
                          "[--expansions N]",
                          "Checks a parking lot (its boundary, obstacles, start and goals; every goal "
                          "reachable) and optionally demonstrations recorded in it (on the lot, no "
                          "collision). Exit 1 with one line naming what is wrong.",
                          {{"lot", "FILE", "the lot file", ""},
                           {"demos", "FILE", "demonstrations to check against the lot", ""},
                           {"planner", "P", "bitstar or hybrid-astar", "hybrid-astar"},
                           {"iterations", "N", "BIT* iterations per goal", "1500"},
                           {"expansions", "N", "hybrid-A* expansions per goal", "5000"}}),
              CheckLot}});
  commands.push_back(batch::TaskCommand{
      "parking-learn", "learn each style in the training lot, plan the test lots under it",
      Command{CommandSpec("apprentice parking-learn [--assets DIR] [--algo A] [--planner P] [--iterations N] "
                          "[--plan-iterations N] [--test-iterations N] [--expansions N]",
                          "Learns each style from its demonstrations (Abbeel & Ng projection on path "
                          "features in the training lot, or Maximum Margin Planning across training and "
                          "training-2), plans the test lots under the learned cost and reports the "
                          "features of both.",
                          {{"assets", "DIR", "folder of the parking-lot presets", "assets/parking_lot"},
                           {"algo", "A", "projection or mmp", "projection"},
                           {"planner", "P", "bitstar or hybrid-astar", "hybrid-astar"},
                           {"expansions", "N", "hybrid-A* expansions per goal", "5000"},
                           {"iterations", "N", "learner iterations", "20"},
                           {"plan-iterations", "N", "BIT* iterations per goal while learning", "1500"},
                           {"test-iterations", "N", "BIT* iterations per goal in the test lots", "4000"}}),
              Learn}});
  commands.push_back(batch::TaskCommand{
      "parking-styles", "learn the three styles by MMP, plan every test lot, print the table and draw the grid",
      Command{CommandSpec("apprentice parking-styles [--assets DIR] [--iterations N] [--rate R] [--loss L] "
                          "[--expansions N] [--learn-expansions N] [--per-feature-steps] [--initial true] [--png FILE]",
                          "Learns each style by Maximum Margin Planning across training and training-2 "
                          "(or keeps the initial, length-only weights with --initial true), plans "
                          "test-behind, test-aisle and test-angled under it, prints a markdown table "
                          "(length, reverse share, cusps, against-lane share, minimum clearance, which "
                          "end parks first) and the weights, and with --png draws the 3 styles x 3 lots grid.",
                          {{"assets", "DIR", "folder of the parking-lot presets", "assets/parking_lot"},
                           {"iterations", "N", "MMP steps", "20"},
                           {"rate", "R", "MMP step size r in a_t = r/sqrt(t)", "1"},
                           {"loss", "L", "MMP loss per normalised metre off the demonstration", "0.1"},
                           {"planner", "P", "bitstar or hybrid-astar", "hybrid-astar"},
                           {"expansions", "N", "hybrid-A* expansions per goal", "5000"},
                           {"learn-expansions", "N", "the learner's own budget in the training lots; default --expansions"},
                           {"per-feature-steps", "", "AdaGrad's per-feature MMP steps, w_j -= r g_j / sqrt(sum of g_j^2), "
                                                    "instead of a_t = r/sqrt(t) (docs/workbench-parking.md)"},
                           {"initial", "B", "true: the initial weights instead of learned ones", "false"},
                           {"png", "FILE", "write the grid picture here", ""}}),
              Styles}});
  return commands;
}

}  // namespace apprentice::tasks::parking
