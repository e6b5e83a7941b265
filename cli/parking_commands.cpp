#include "cli/parking_commands.h"

#include <cstdio>

#include "engine/json_io.h"
#include "tasks/parking_lot/learning.h"

namespace apprentice::cli {
namespace {

using engine::Json;
namespace pk = tasks::parking;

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

int Record(const Args& args, std::ostream& out, std::ostream& err) {
  const std::string dir = args.Get("assets");
  const pk::Lot lot = Unwrap(pk::LoadLot(dir + "/training.json"));
  const pk::LotPlanner planner(lot);
  pk::PlannerOptions opt;
  opt.iterations = static_cast<int>(IntArg(args, "iterations", 1, 1000000));
  Json written = Json::array();
  for (const std::string& style : pk::StyleNames()) {
    const auto demos = Unwrap(pk::RecordStyle(planner, style, opt));
    const std::string path = dir + "/demos-" + style + ".json";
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
  opt.learner_iterations = static_cast<int>(IntArg(args, "iterations", 1, 1000));
  opt.learn_planner.iterations = static_cast<int>(IntArg(args, "plan-iterations", 1, 1000000));
  opt.test_planner.iterations = static_cast<int>(IntArg(args, "test-iterations", 1, 1000000));
  Json styles = Json::array();
  for (const std::string& style : pk::StyleNames()) {
    const auto demos = Unwrap(pk::LoadDemonstrations(dir + "/demos-" + style + ".json", training_lot));
    const pk::StyleReport r = Unwrap(pk::LearnStyle(training, style, demos, test_ptrs, opt));
    err << "== " << style << ": " << r.iterations << " iterations, " << r.seconds << " s, |mu_E - mu| = " << r.distance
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
                                 {"styles", styles}})
      << "\n";
  return 0;
}

}  // namespace

void AddParkingCommands(std::map<std::string, Command>& commands) {
  commands.emplace(
      "parking-record",
      Command{CommandSpec("apprentice parking-record [--assets DIR] [--iterations N]",
                          "Plans each goal of DIR/training.json under the three styles' costs, drives "
                          "the plans with the Box2D car and writes DIR/demos-<style>.json.",
                          {{"assets", "DIR", "folder of the parking-lot presets", "assets/parking_lot"},
                           {"iterations", "N", "planner iterations per goal", "4000"}}),
              Record});
  commands.emplace(
      "parking-learn",
      Command{CommandSpec("apprentice parking-learn [--assets DIR] [--iterations N] [--plan-iterations N] "
                          "[--test-iterations N]",
                          "Learns each style from its demonstrations in the training lot (Abbeel & Ng "
                          "projection on path features), plans the test lots under the learned cost and "
                          "reports the features of both.",
                          {{"assets", "DIR", "folder of the parking-lot presets", "assets/parking_lot"},
                           {"iterations", "N", "learner iterations", "20"},
                           {"plan-iterations", "N", "planner iterations per goal while learning", "1500"},
                           {"test-iterations", "N", "planner iterations per goal in the test lots", "4000"}}),
              Learn});
}

}  // namespace apprentice::cli
