#include "tasks/helicopter/commands.h"

#include <chrono>
#include <cstdio>

#include "engine/json_io.h"
#include "tasks/helicopter/ilqr.h"
#include "tasks/helicopter/learning.h"
#include "tasks/helicopter/pilot.h"

namespace apprentice::tasks::helicopter {
namespace {

using namespace batch;  // Args, CommandError, Unwrap, Check
using engine::Json;

std::string FlightsFile(const std::string& dir, const std::string& m) { return dir + "/flights-" + m + ".json"; }

int TeachCommand(const Args& args, std::ostream& out, std::ostream& err) {
  const std::string dir = args.Get("assets");
  const double gust = Airfield{}.gust;
  Json written = Json::array();
  for (const std::string& m : ManoeuvreNames()) {
    std::vector<Flight> flights;
    for (uint64_t seed : TeacherSeeds(m)) flights.push_back(TeacherFlight(m, seed, gust));
    Check(SaveFlights(FlightsFile(dir, m), flights));
    char line[160];
    std::snprintf(line, sizeof line, "%-15s %zu flights, %d–%d samples\n", m.c_str(), flights.size(), flights.front().Size(),
                  flights.back().Size());
    err << line;
    written.push_back(FlightsFile(dir, m));
  }
  out << engine::FormatJson(Json{{"format", "apprentice.report"}, {"version", 1}, {"written", written}}) << "\n";
  return 0;
}

Json Errors(const TrackingError& e) {
  return Json{{"position_rms_m", e.position}, {"pitch_rms_rad", e.pitch}, {"crashed", e.crashed}, {"completed", e.completed}};
}

int LearnCommand(const Args& args, std::ostream& out, std::ostream& err) {
  const std::string dir = args.Get("assets");
  std::vector<std::string> manoeuvres;
  if (args.Get("manoeuvre") == "all") manoeuvres = ManoeuvreNames();
  else if (KnownManoeuvre(args.Get("manoeuvre"))) manoeuvres = {args.Get("manoeuvre")};
  else throw CommandError{"--manoeuvre: one of flip, loop, tumble, nose-in-funnel, tail-in-funnel or all"};
  Json results = Json::array();
  for (const std::string& m : manoeuvres) {
    const std::vector<Flight> flights = Unwrap(LoadFlights(FlightsFile(dir, m)));
    Airfield field;
    field.manoeuvre = m;
    const auto t0 = std::chrono::steady_clock::now();
    const Apprenticeship a = Unwrap(LearnManoeuvre(flights, field));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const Flight clean = CleanReference(m);
    const AlignedError target_vs_clean = AlignedRms(clean.states, a.target.states);
    double single = 0;
    for (const Flight& f : flights) {
      const AlignedError e = AlignedRms(clean.states, f.states);
      single += (e.position) / flights.size();
    }
    char line[400];
    std::snprintf(line, sizeof line,
                  "%-15s model held-out RMS (ax az α) %.3f %.3f %.3f vs constant %.2f %.2f %.2f | iLQR %.3f m %.3f rad%s | "
                  "true-model iLQR %.3f m %.3f rad | TV-LQR %.3f m %.3f rad | open loop %.2f m %.2f rad%s | "
                  "best demo (aligned) %.3f m %.3f rad | target vs clean %.3f m, single flights %.3f m | %.2f s\n",
                  m.c_str(), a.held_out.rms[0], a.held_out.rms[1], a.held_out.rms[2], a.held_out.rms_constant[0],
                  a.held_out.rms_constant[1], a.held_out.rms_constant[2], a.error.position, a.error.pitch,
                  a.error.completed ? "" : " (not completed)", a.error_true_model.position, a.error_true_model.pitch,
                  a.error_tvlqr.position, a.error_tvlqr.pitch, a.error_open_loop.position, a.error_open_loop.pitch,
                  a.error_open_loop.crashed ? " crashed" : "",
                  a.best_aligned.position, a.best_aligned.pitch, target_vs_clean.position, single, seconds);
    err << line;
    const StateWeights q = a.reward.MeanQ();
    results.push_back(Json{
        {"manoeuvre", m},
        {"flights", flights.size()},
        {"target_steps", a.target.Size()},
        {"model_held_out_rms", Json{{"ax", a.held_out.rms[0]}, {"az", a.held_out.rms[1]}, {"alpha", a.held_out.rms[2]}}},
        {"constant_model_rms", Json{{"ax", a.held_out.rms_constant[0]}, {"az", a.held_out.rms_constant[1]}, {"alpha", a.held_out.rms_constant[2]}}},
        {"reward_mean_q", Json::array({q[0], q[1], q[2], q[3], q[4], q[5]})},
        {"reward_r", Json::array({a.reward.r[0], a.reward.r[1]})},
        {"controller", "receding-horizon iLQR, " + std::to_string(a.receding.horizon_steps) + " steps, re-planned every " +
                           std::to_string(a.receding.replan_every)},
        {"ilqr_learned_model", Errors(a.error)},
        {"ilqr_true_model", Errors(a.error_true_model)},
        {"tvlqr_learned_model", Errors(a.error_tvlqr)},
        {"open_loop_mean_controls", Errors(a.error_open_loop)},
        {"best_demonstration", Json{{"flight", a.best_flight}, {"aligned_position_rms_m", a.best_aligned.position},
                                    {"aligned_pitch_rms_rad", a.best_aligned.pitch}, {"timed_position_rms_m", a.best_timed.position},
                                    {"timed_pitch_rms_rad", a.best_timed.pitch}}},
        {"target_vs_clean_reference_m", target_vs_clean.position},
        {"single_flights_vs_clean_reference_m", single},
        {"seconds", seconds}});
  }
  out << engine::FormatJson(Json{{"format", "apprentice.report"}, {"version", 1}, {"task", "helicopter"}, {"results", results}}) << "\n";
  return 0;
}

std::string Cell(const TrackingError& e) {
  char c[80];
  std::snprintf(c, sizeof c, "%.3f m, %.3f rad, %s", e.position, e.pitch, e.completed ? "ok" : (e.crashed ? "crashed" : "not completed"));
  return c;
}

// The measured table of docs/helicopter.md: the receding-horizon iLQR with each reward, on the
// learned and the true model, beside the TV-LQR and the best demonstration, all on the test gusts.
int CompareCommand(const Args& args, std::ostream& out, std::ostream& err) {
  const std::string dir = args.Get("assets");
  std::vector<std::string> manoeuvres;
  if (args.Get("manoeuvre") == "all") manoeuvres = ManoeuvreNames();
  else if (KnownManoeuvre(args.Get("manoeuvre"))) manoeuvres = {args.Get("manoeuvre")};
  else throw CommandError{"--manoeuvre: one of flip, loop, tumble, nose-in-funnel, tail-in-funnel or all"};
  RecedingOptions options;
  options.horizon_steps = static_cast<int>(Unwrap(args.GetInt("horizon", 1, 1000)));
  options.replan_every = static_cast<int>(Unwrap(args.GetInt("replan", 1, 1000)));
  err << "| manoeuvre | reward | iLQR, learned model | iLQR, true model | TV-LQR, learned model | best demo, aligned | best demo, time-indexed |\n"
         "|---|---|---|---|---|---|---|\n";
  Json results = Json::array();
  for (const std::string& m : manoeuvres) {
    const std::vector<Flight> flights = Unwrap(LoadFlights(FlightsFile(dir, m)));
    Airfield field;
    field.manoeuvre = m;
    const Apprenticeship a = Unwrap(LearnManoeuvre(flights, field));
    const LearnedStepModel learned(a.model), truth(TrueDynamics(Vehicle{}));
    char best[120];
    std::snprintf(best, sizeof best, "%.3f m, %.3f rad | %.3f m, %.3f rad", a.best_aligned.position, a.best_aligned.pitch,
                  a.best_timed.position, a.best_timed.pitch);
    Json rows = Json::array();
    const std::pair<const char*, const Reward*> rewards[] = {
        {"inverse variance", &a.reward_variance}, {"uniform", &a.reward_uniform}, {"feature matching", &a.matching.reward}};
    for (const auto& [name, reward] : rewards) {
      const TrackingError il = Tracking(FlyReceding(learned, a.target, *reward, field.gust, field.test_seed, options).flight, a.target);
      const TrackingError it = Tracking(FlyReceding(truth, a.target, *reward, field.gust, field.test_seed, options).flight, a.target);
      Result<TrackingController> lqr = TrackingController::Solve(a.model, a.target, *reward, Vehicle{});
      const TrackingError lq = Tracking(FlyTarget(a.target, lqr ? &*lqr : nullptr, field.gust, field.test_seed), a.target);
      err << "| " << ManoeuvreLabel(m) << " | " << name << " | " << Cell(il) << " | " << Cell(it) << " | " << Cell(lq) << " | "
          << best << " |\n";
      rows.push_back(Json{{"reward", name}, {"ilqr_learned_model", Errors(il)}, {"ilqr_true_model", Errors(it)}, {"tvlqr_learned_model", Errors(lq)}});
    }
    Json w = Json::array(), phi0 = Json::array(), phi = Json::array();
    for (int j = 0; j < kNumRewardFeatures; ++j)
      w.push_back(a.matching.weights[j]), phi0.push_back(a.matching.features_initial[j]), phi.push_back(a.matching.features[j]);
    results.push_back(Json{{"manoeuvre", m},
                           {"rows", rows},
                           {"feature_matching", Json{{"weights", w}, {"features_uniform", phi0}, {"features_learned", phi},
                                                     {"margin_uniform", a.matching.margin_initial}, {"margin_learned", a.matching.margin},
                                                     {"chosen_iteration", a.matching.chosen}}},
                           {"best_demonstration", Json{{"aligned_position_rms_m", a.best_aligned.position}, {"aligned_pitch_rms_rad", a.best_aligned.pitch},
                                                       {"timed_position_rms_m", a.best_timed.position}, {"timed_pitch_rms_rad", a.best_timed.pitch}}}});
  }
  out << engine::FormatJson(Json{{"format", "apprentice.report"}, {"version", 1}, {"task", "helicopter"}, {"results", results}}) << "\n";
  return 0;
}

}  // namespace

std::vector<batch::TaskCommand> BatchCommands() {
  using batch::Command;
  using batch::CommandSpec;
  std::vector<batch::TaskCommand> commands;
  commands.push_back(batch::TaskCommand{
      "helicopter-teach", "fly the scripted teacher's five imperfect flights of each manoeuvre",
      Command{CommandSpec("apprentice helicopter-teach [--assets DIR]",
                          "Flies the scripted pilot (timing jitter, offsets, control noise, gusts of 0.6 m/s; "
                          "docs/helicopter.md) five times per manoeuvre and writes DIR/flights-<manoeuvre>.json.",
                          {{"assets", "DIR", "folder of the helicopter's flights", "assets/helicopter"}}),
              TeachCommand}});
  commands.push_back(batch::TaskCommand{
      "helicopter-learn", "learn the dynamics, the target and the reward, fly the receding-horizon iLQR",
      Command{CommandSpec("apprentice helicopter-learn [--assets DIR] [--manoeuvre ID|all]",
                          "Runs the apprenticeship loop on DIR/flights-<manoeuvre>.json: the dynamics model's "
                          "held-out error, the DTW target against the clean reference, the receding-horizon iLQR's "
                          "tracking error in the true simulator (learned and true model) beside the TV-LQR, the "
                          "open-loop replay and the best demonstration. A line per manoeuvre on stderr, JSON on stdout.",
                          {{"assets", "DIR", "folder of the helicopter's flights", "assets/helicopter"},
                           {"manoeuvre", "ID", "flip, loop, tumble, nose-in-funnel, tail-in-funnel or all", "all"}}),
              LearnCommand}});
  commands.push_back(batch::TaskCommand{
      "helicopter-compare", "fly the receding-horizon iLQR with each reward and compare it with the demonstrations",
      Command{CommandSpec("apprentice helicopter-compare [--assets DIR] [--manoeuvre ID|all] [--horizon N] [--replan N]",
                          "Per manoeuvre and reward (inverse variance, uniform, feature matching): the tracking error "
                          "and success of the receding-horizon iLQR on the learned and on the true model, of the TV-LQR, "
                          "and of the best demonstration, in the true simulator on the test gusts. A markdown table on "
                          "stderr (docs/helicopter.md), JSON on stdout.",
                          {{"assets", "DIR", "folder of the helicopter's flights", "assets/helicopter"},
                           {"manoeuvre", "ID", "flip, loop, tumble, nose-in-funnel, tail-in-funnel or all", "all"},
                           {"horizon", "N", "iLQR horizon in 10 ms steps", "100"},
                           {"replan", "N", "re-plan every N steps", "5"}}),
              CompareCommand}});
  return commands;
}

}  // namespace apprentice::tasks::helicopter
