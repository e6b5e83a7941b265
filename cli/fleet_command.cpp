// `apprentice fleet --task ID --condition robot-gated|human-gated|both [--users U] ...`
// (fleet_command.h): opens the task's world, and for each simulated person u = 0 … U−1 and each
// condition runs one FleetRunner session with fleet seed S + u and person seed S·1000 + u (so
// both conditions of a person see the same worlds and the same person), writes every session's
// JSON, one CSV of all of them, and with both conditions the comparison (robot-gated against
// human-gated, relative change of the means); prints the summary document on stdout.

#include "cli/fleet_command.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <system_error>
#include <thread>

#include "cli/png_plot.h"
#include "cli/task_commands.h"
#include "engine/imitation/fleet.h"
#include "engine/imitation/fleet_person.h"
#include "engine/json_io.h"
#include "tasks/imitation_run.h"
#include "tasks/registry.h"

namespace apprentice::cli {
namespace {

using engine::Json;
using namespace tasks::batch;
namespace im = imitation;

struct MeanSe {
  double mean = 0.0, se = 0.0;
};

MeanSe Summarise(const std::vector<double>& v) {
  MeanSe r;
  if (v.empty()) return r;
  for (double x : v) r.mean += x;
  r.mean /= static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0.0;
    for (double x : v) ss += (x - r.mean) * (x - r.mean);
    r.se = std::sqrt(ss / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
  }
  return r;
}

// the headline metrics of the paper's comparison, by name
const std::vector<std::pair<std::string, double im::FleetMetrics::*>>& Headline() {
  static const std::vector<std::pair<std::string, double im::FleetMetrics::*>> h = {
      {"human_seconds", &im::FleetMetrics::human_seconds},
      {"idle_seconds", &im::FleetMetrics::idle_seconds},
      {"throughput", &im::FleetMetrics::throughput},
      {"autonomous_success_rate", &im::FleetMetrics::autonomous_success_rate},
      {"learner_improvement", &im::FleetMetrics::learner_improvement}};
  return h;
}

Json ConditionSummary(const std::vector<im::FleetMetrics>& sessions) {
  Json s = Json::object();
  const auto put = [&](const std::string& name, const std::vector<double>& v) {
    const MeanSe m = Summarise(v);
    s[name] = Json{{"mean", m.mean}, {"standard_error", m.se}};
  };
  std::vector<double> interventions, pairs;
  for (const im::FleetMetrics& m : sessions) interventions.push_back(m.interventions), pairs.push_back(m.side_pairs);
  put("interventions", interventions);
  put("side_pairs", pairs);
  for (const auto& [name, field] : Headline()) {
    std::vector<double> v;
    for (const im::FleetMetrics& m : sessions) v.push_back(m.*field);
    put(name, v);
  }
  return s;
}

// The comparison's curves over the session: cumulative tasks completed, the person's time at the
// robots and the concentration pairs found, one line per condition (Okabe–Ito blue and vermillion).
void WriteComparisonPlots(const std::string& dir, const im::FleetMetrics& robot, const im::FleetMetrics& human,
                          std::ostream& err) {
  struct Curve {
    const char* file;
    const char* title;
    const char* y_label;
    double (*value)(const im::FleetTimelinePoint&);
  };
  const Curve curves[] = {
      {"comparison-tasks.png", "Tasks completed (whole fleet)", "tasks", [](const im::FleetTimelinePoint& p) { return double(p.successes); }},
      {"comparison-human-time.png", "The person's time at the robots", "seconds", [](const im::FleetTimelinePoint& p) { return p.human_seconds; }},
      {"comparison-pairs.png", "Concentration pairs found", "pairs", [](const im::FleetTimelinePoint& p) { return double(p.side_pairs); }},
  };
  for (const Curve& c : curves) {
    PlotSpec spec;
    spec.title = std::string(c.title) + " (simulated person)";
    spec.x_label = "simulated minutes";
    spec.y_label = c.y_label;
    spec.legend_top = false;
    for (const auto& [m, rgb] : {std::pair{&robot, 0x0072b2u}, std::pair{&human, 0xd55e00u}}) {
      PlotSeries s;
      s.label = m->condition;
      s.rgb = rgb;
      for (const im::FleetTimelinePoint& p : m->timeline) s.x.push_back(p.minute), s.y.push_back(c.value(p));
      spec.series.push_back(std::move(s));
    }
    const std::string path = (std::filesystem::path(dir) / c.file).string();
    if (Status st = WritePlotPng(path, spec); !st) err << "fleet: no plot " << path << ": " << st.error().message << "\n";
  }
}

int Fleet(const Args& a, std::ostream& out, std::ostream& err) {
  const auto t0 = std::chrono::steady_clock::now();
  const tasks::TaskInfo& info = TaskArg(a);
  if (!info.make) throw CommandError{"the task " + info.id + " cannot be made outside the workbench", 2};
  std::unique_ptr<tasks::Task> task = info.make();
  if (a.Has("preset") && a.Has("world")) throw CommandError{"--preset and --world exclude each other", 2};
  Json world;
  if (a.Has("world")) {
    Check(task->Open(a.Get("world")));
    world = Json{{"file", a.Get("world")}};
  } else {
    const std::vector<tasks::TaskPreset> presets = task->Presets();
    if (presets.empty()) throw CommandError{"the task " + info.id + " has no presets; pass --world FILE", 2};
    const std::string preset = a.Has("preset") ? a.Get("preset") : presets.front().id;
    Check(task->OpenPreset(preset));
    world = Json{{"preset", preset}};
  }

  const std::string condition = a.Get("condition");
  std::vector<im::FleetCondition> conditions;
  if (condition == "both") {
    conditions = {im::FleetCondition::kRobotGated, im::FleetCondition::kHumanGated};
  } else {
    Result<im::FleetCondition> c = im::ParseCondition(condition);
    if (!c) throw CommandError{"--condition: " + c.error().message.substr(0, c.error().message.size() - 1) + ", both)", 2};
    conditions = {*c};
  }
  im::FleetOptions options;
  options.robots = static_cast<int>(IntArg(a, "robots", 1, im::kMaxFleetRobots));
  options.minutes = DoubleArg(a, "minutes");
  if (!(options.minutes > 0) || options.minutes > 1440) throw CommandError{"--minutes must be in (0, 1440], not " + a.Get("minutes"), 2};
  options.steps_per_second = DoubleArg(a, "rate");
  if (!(options.steps_per_second > 0) || options.steps_per_second > 1000) throw CommandError{"--rate must be in (0, 1000] steps per second", 2};
  const uint64_t seed = static_cast<uint64_t>(IntArg(a, "seed", 0, 1LL << 40));
  const int users = static_cast<int>(IntArg(a, "users", 1, 100));
  options.demonstration_episodes = static_cast<int>(IntArg(a, "demos", 1, 1000));
  options.q_steps = static_cast<int>(IntArg(a, "q-steps", 0, 100000));
  options.q_learning = options.q_steps > 0;
  options.q_refit_steps = static_cast<int>(IntArg(a, "q-refit-steps", -1, 100000));
  options.target_rate = DoubleArg(a, "target-rate");
  if (!(options.target_rate > 0 && options.target_rate < 1)) throw CommandError{"--target-rate must be in (0, 1)", 2};
  im::SimulatedPersonOptions person_options;
  person_options.reaction_seconds = DoubleArg(a, "reaction");
  person_options.noise = DoubleArg(a, "noise");
  if (!(person_options.reaction_seconds >= 0 && person_options.reaction_seconds <= 60)) throw CommandError{"--reaction must be in [0, 60] seconds", 2};
  if (!(person_options.noise >= 0 && person_options.noise <= 1)) throw CommandError{"--noise must be in [0, 1]", 2};
  // the attention split of the human-gated person: a look of glance-seconds every glance-every
  person_options.glance_every_seconds = DoubleArg(a, "glance-every");
  person_options.glance_seconds = DoubleArg(a, "glance-seconds");
  if (!(person_options.glance_every_seconds > 0 && person_options.glance_every_seconds <= 600))
    throw CommandError{"--glance-every must be in (0, 600] seconds", 2};
  if (!(person_options.glance_seconds >= 0 && person_options.glance_seconds <= 60))
    throw CommandError{"--glance-seconds must be in [0, 60] seconds", 2};

  std::unique_ptr<im::Environment> prototype = task->MakeEnvironment();
  if (!prototype) throw CommandError{"the task " + info.id + " gives no environment on this world (is it valid, with a goal?)"};
  if (!task->MakeExpert()) throw CommandError{"the task " + info.id + " has no expert for the simulated person to drive with"};
  options.policy = tasks::DefaultImitationPolicy(*prototype);
  if (a.Has("policy")) options.policy.kind = a.Get("policy");
  options.policy.members = static_cast<int>(IntArg(a, "members", 2, 50));

  const std::string dir = a.Get("out");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw CommandError{"cannot create the folder " + dir + ": " + ec.message()};

  // Every session is independent (its own runner, person, expert and copy of the world), so they
  // run on `--threads` threads; each job writes only its own slot and the results are collected
  // in (person, condition) order, so the files are the same whatever the thread count.
  struct Job {
    im::FleetOptions options;
    im::SimulatedPersonOptions person;
    std::unique_ptr<im::Environment> world;
    std::unique_ptr<im::Expert> person_expert, runner_expert;  // made here: the task is not thread safe
    int user = 0;
    im::FleetMetrics metrics;
    std::string error;
  };
  std::vector<Job> jobs;
  for (int u = 0; u < users; ++u) {
    for (im::FleetCondition c : conditions) {
      Job j;
      j.options = options;
      j.options.condition = c;
      j.options.seed = seed + static_cast<uint64_t>(u);
      j.person = person_options;
      j.person.seed = seed * 1000 + static_cast<uint64_t>(u);
      j.world = prototype->Clone();
      j.person_expert = task->MakeExpert();
      j.runner_expert = task->MakeExpert();
      j.user = u;
      jobs.push_back(std::move(j));
    }
  }
  const int threads = static_cast<int>(std::min<int64_t>(
      a.Has("threads") ? IntArg(a, "threads", 1, 256) : std::max(1u, std::thread::hardware_concurrency()),
      static_cast<int64_t>(jobs.size())));
  std::atomic<size_t> next{0};
  const auto work = [&jobs, &next] {
    for (size_t k; (k = next.fetch_add(1)) < jobs.size();) {
      Job& j = jobs[k];
      im::SimulatedPerson person(std::move(j.person_expert), j.person);
      Result<std::unique_ptr<im::FleetRunner>> runner = im::FleetRunner::Make(*j.world, std::move(j.runner_expert), &person, j.options);
      if (!runner) {
        j.error = runner.error().message;
        continue;
      }
      if (Status st = (*runner)->Run(); !st) {
        j.error = st.error().message;
        continue;
      }
      j.metrics = (*runner)->Metrics();
    }
  };
  {
    std::vector<std::jthread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
  }  // joined
  std::map<im::FleetCondition, std::vector<im::FleetMetrics>> by_condition;
  std::vector<im::FleetMetrics> all;
  for (Job& j : jobs) {
    if (!j.error.empty()) throw CommandError{j.error};
    im::FleetMetrics m = std::move(j.metrics);
    const im::FleetCondition c = j.options.condition;
    const int u = j.user;
    m.task = info.id;
    err << "fleet " << im::ConditionName(c) << (users > 1 ? ", person " + std::to_string(u + 1) : std::string()) << ": "
        << m.interventions << " interventions (" << m.human_seconds << " s), idle " << m.idle_seconds << " s, "
        << m.successes << " tasks (" << m.throughput << " per robot-minute), autonomous success "
        << m.autonomous_success_rate << ", pairs " << m.side_pairs << ", |D| " << m.dataset_size << "\n";
    const std::string name = std::string("session-") + im::ConditionName(c) + (users > 1 ? "-" + std::to_string(u + 1) : "") + ".json";
    Check(im::SaveFleetSession(m, (std::filesystem::path(dir) / name).string()));
    by_condition[c].push_back(m);
    all.push_back(std::move(m));
  }
  Check(im::SaveFleetCsv(all, (std::filesystem::path(dir) / "sessions.csv").string()));

  Json summary = Json::object();
  for (const auto& [c, sessions] : by_condition) summary[im::ConditionName(c)] = ConditionSummary(sessions);
  Json doc{{"format", "apprentice.fleet_study"},
           {"version", 1},
           {"task", info.id},
           {"world", world},
           {"robots", options.robots},
           {"minutes", options.minutes},
           {"steps_per_second", options.steps_per_second},
           {"seed", seed},
           {"users", users},
           {"simulated", true},
           {"summary", summary}};
  if (conditions.size() == 2) {
    const Json& r = summary["robot-gated"];
    const Json& h = summary["human-gated"];
    Json change = Json::object();
    for (const auto& [name, value] : r.items()) {
      const double hm = h[name]["mean"].get<double>(), rm = value["mean"].get<double>();
      change[name] = hm != 0.0 ? Json((rm - hm) / std::abs(hm)) : Json(nullptr);
    }
    doc["robot_gated_vs_human_gated"] = change;
    if (users == 1) {
      const im::FleetMetrics& robot = by_condition[conditions[0]][0];
      const im::FleetMetrics& human = by_condition[conditions[1]][0];
      Check(engine::SaveJson((std::filesystem::path(dir) / "comparison.json").string(), im::FleetComparisonJson(robot, human)));
      WriteComparisonPlots(dir, robot, human, err);
    }
  }
  doc["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Check(engine::SaveJson((std::filesystem::path(dir) / "study.json").string(), doc));
  err << "wrote " << dir << " (" << all.size() << " session(s))\n";
  out << engine::FormatJson(doc);
  return 0;
}

}  // namespace

void AddFleetCommand(std::map<std::string, Command>& commands) {
  commands.emplace(
      "fleet",
      Command{CommandSpec("apprentice fleet --task ID --condition robot-gated|human-gated|both [--robots N] [--minutes M] "
                          "[--users U] [--seed S] --out DIR",
                          "A fleet of N robots of one task asking one simulated person for help (docs/fleet.md): "
                          "robot-gated (ThriftyDAgger: robots ask when novel or risky) or human-gated (HG-DAgger: "
                          "the person watches and takes over), the person playing a concentration game while free. "
                          "Minutes are simulated, not wall time. With --condition both, each simulated person runs "
                          "both conditions on the same seeds and the comparison is written. DIR gets one JSON per "
                          "session, sessions.csv and study.json (also on stdout).",
                          {{"task", "ID", "the task (" + tasks::TaskIds() + ")", tasks::DefaultTask().id},
                           {"preset", "P", "the task's preset (default: its first)"},
                           {"world", "FILE", "the task's world file"},
                           {"condition", "C", "robot-gated, human-gated or both", "", true},
                           {"robots", "N", "robots in the fleet, 1 to 8", "3"},
                           {"minutes", "M", "simulated minutes per session", "10"},
                           {"rate", "HZ", "steps per simulated second", "10"},
                           {"users", "U", "simulated people (each runs every condition)", "1"},
                           {"seed", "S", "seed of the worlds (S + person) and of the people", "1"},
                           {"demos", "N", "expert demonstration episodes before the session", "3"},
                           {"policy", "KIND", "tabular, linear-softmax, knn, mlp (default: knn for discrete actions, mlp otherwise)"},
                           {"members", "N", "bootstrapped ensemble members", "5"},
                           {"target-rate", "A", "ThriftyDAgger's target rate α of the gate's thresholds", "0.01"},
                           {"q-steps", "N", "gradient steps per fit of ThriftyDAgger's Q_G (0: no risk gate)", "300"},
                           {"q-refit-steps", "N", "gradient steps of every later Q_G fit, warm-started (-1: from scratch with --q-steps)", "50"},
                           {"reaction", "SECONDS", "the simulated person's reaction time", "1"},
                           {"noise", "P", "the share of the person's actions that are random", "0.05"},
                           {"glance-every", "SECONDS", "human-gated: the simulated person looks up from the game this often", "4"},
                           {"glance-seconds", "SECONDS", "human-gated: each look at the fleet costs this much of the game", "1"},
                           {"threads", "N", "sessions run at once (default: the machine's cores; results do not depend on it)"},
                           {"out", "DIR", "output folder", "", true}}),
              Fleet});
}

}  // namespace apprentice::cli
