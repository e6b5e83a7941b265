#include "tasks/highway/road.h"

#include "tasks/highway/drivers.h"
#include "tasks/highway/mdp.h"

namespace apprentice::tasks::highway {

using engine::Json;
using engine::JsonCursor;
using engine::JsonFormatError;

Status Road::Validate() const {
  if (Status s = traffic.Validate(); !s) return s;
  if (demo_steps < 1 || demo_steps > 100000) return Error{"the demonstration length must be 1 … 100000 steps"};
  return Status::Ok();
}

DrivenDemonstration Drive(const Demonstration& demo) {
  DrivenDemonstration out;
  Simulator sim(demo.traffic, demo.seed);
  out.states.reserve(demo.actions.size());
  for (int a : demo.actions) {
    out.states.push_back(sim.Discretise());
    sim.Step(a);
  }
  out.collisions = sim.collisions();
  return out;
}

Demonstration Record(const std::string& name, const TrafficSettings& traffic, uint64_t seed, int steps,
                     const std::function<int(const Simulator&)>& driver) {
  Demonstration demo;
  demo.driver = name;
  demo.seed = seed;
  demo.traffic = traffic;
  Simulator sim(traffic, seed);
  for (int t = 0; t < steps; ++t) {
    const int a = driver(sim);
    demo.actions.push_back(a);
    sim.Step(a);
  }
  return demo;
}

Result<Demonstration> RecordStyle(const std::string& style, const Road& road) {
  if (!IsStyle(style)) return Error{"no driving style \"" + style + "\""};
  return Record(style, road.traffic, road.training_seed, road.demo_steps,
                [&](const Simulator& sim) { return *StyleAction(style, sim); });
}

engine::Trajectory TrajectoryOf(const Demonstration& demo) {
  engine::Trajectory t;
  for (const DiscreteState& s : Drive(demo).states) t.states.push_back(StateIndex(s));
  t.actions.assign(demo.actions.begin(), demo.actions.end());
  return t;
}

Eigen::VectorXd EmpiricalMu(const std::vector<Demonstration>& demos) {
  Eigen::VectorXd mu = Eigen::VectorXd::Zero(kNumFeatures);
  for (const Demonstration& d : demos) {
    double g = 1.0;
    for (const DiscreteState& s : Drive(d).states) {
      const auto [lane, distance] = ActiveFeatures(s);
      mu[lane] += g;
      if (distance >= 0) mu[distance] += g;
      g *= kGamma;
    }
  }
  if (!demos.empty()) mu *= (1.0 - kGamma) / static_cast<double>(demos.size());
  return mu;
}

namespace {

Json TrafficJson(const TrafficSettings& t) {
  Json lanes = Json::array();
  for (int l = 0; l < kNumTrafficLanes; ++l)
    lanes.push_back(Json{{"lane", LaneNames()[static_cast<size_t>(l + 1)]}, {"speed", Json::array({t.speed_lo[l], t.speed_hi[l]})}});
  return Json{{"lanes", lanes}, {"spacing", Json::array({t.gap_lo, t.gap_hi})}, {"first_ahead", t.first_ahead}};
}

TrafficSettings TrafficFrom(const JsonCursor& j) {
  TrafficSettings t;
  const JsonCursor lanes = j["lanes"];
  if (lanes.ArraySize() != kNumTrafficLanes) lanes.Fail("an array of 3 traffic lanes (left, middle, right)");
  for (size_t l = 0; l < kNumTrafficLanes; ++l) {
    const JsonCursor speed = lanes.At(l)["speed"];
    if (speed.ArraySize() != 2) speed.Fail("[low, high] in m/s");
    t.speed_lo[l] = speed.At(0).Number(0.0, 1000.0);
    t.speed_hi[l] = speed.At(1).Number(0.0, 1000.0);
  }
  const JsonCursor gap = j["spacing"];
  if (gap.ArraySize() != 2) gap.Fail("[low, high] in m");
  t.gap_lo = gap.At(0).Number(0.0, 1e6);
  t.gap_hi = gap.At(1).Number(0.0, 1e6);
  t.first_ahead = j["first_ahead"].Number(0.0, 1e6);
  if (Status s = t.Validate(); !s) throw JsonFormatError{j.pointer(), s.error().message};
  return t;
}

uint64_t SeedFrom(const JsonCursor& j) { return static_cast<uint64_t>(j.Int(0, (int64_t{1} << 53))); }

}  // namespace

Json RoadToJson(const Road& road) {
  return Json{{"format", kRoadFormat},
              {"version", kRoadVersion},
              {"name", road.name},
              {"description", road.description},
              {"traffic", TrafficJson(road.traffic)},
              {"training_seed", road.training_seed},
              {"test_seed", road.test_seed},
              {"demonstration_steps", road.demo_steps}};
}

Road RoadFromJson(const JsonCursor& root) {
  engine::CheckHeader(root, kRoadFormat, kRoadVersion);
  Road road;
  road.name = root["name"].String();
  if (auto d = root.Find("description")) road.description = d->String();
  road.traffic = TrafficFrom(root["traffic"]);
  road.training_seed = SeedFrom(root["training_seed"]);
  road.test_seed = SeedFrom(root["test_seed"]);
  road.demo_steps = static_cast<int>(root["demonstration_steps"].Int(1, 100000));
  return road;
}

Result<Road> LoadRoad(const std::string& path) {
  Road road;
  if (Status st = engine::LoadJsonDocument(path, [&](const JsonCursor& root) { road = RoadFromJson(root); }); !st)
    return st.error();
  return road;
}

Status SaveRoad(const std::string& path, const Road& road) {
  if (Status st = road.Validate(); !st) return Error{path + ": not saved: " + st.error().message};
  return engine::SaveJson(path, RoadToJson(road));
}

Json DemosToJson(const std::vector<Demonstration>& demos, const std::string& road_name) {
  Json list = Json::array();
  for (const Demonstration& d : demos)
    list.push_back(Json{{"driver", d.driver},
                        {"seed", d.seed},
                        {"rate", 1.0 / kDt},
                        {"traffic", TrafficJson(d.traffic)},
                        {"actions", d.actions}});
  return Json{{"format", kDemosFormat}, {"version", kDemosVersion}, {"road", road_name}, {"demonstrations", list}};
}

std::vector<Demonstration> DemosFromJson(const JsonCursor& root) {
  engine::CheckHeader(root, kDemosFormat, kDemosVersion);
  std::vector<Demonstration> out;
  const JsonCursor list = root["demonstrations"];
  for (size_t i = 0; i < list.ArraySize(); ++i) {
    const JsonCursor j = list.At(i);
    Demonstration d;
    d.driver = j["driver"].String();
    if (d.driver != "keyboard" && !IsStyle(d.driver)) j["driver"].Fail("a driving style or \"keyboard\"");
    d.seed = SeedFrom(j["seed"]);
    if (j["rate"].Number() != 1.0 / kDt) j["rate"].Fail("10 (samples per second)");
    d.traffic = TrafficFrom(j["traffic"]);
    const JsonCursor actions = j["actions"];
    if (actions.ArraySize() == 0 || actions.ArraySize() > 100000) actions.Fail("1 … 100000 actions");
    for (size_t t = 0; t < actions.ArraySize(); ++t) d.actions.push_back(static_cast<int>(actions.At(t).Int(0, kNumActions - 1)));
    out.push_back(std::move(d));
  }
  return out;
}

Result<std::vector<Demonstration>> LoadDemonstrations(const std::string& path) {
  std::vector<Demonstration> demos;
  if (Status st = engine::LoadJsonDocument(path, [&](const JsonCursor& root) { demos = DemosFromJson(root); }); !st)
    return st.error();
  return demos;
}

Status SaveDemonstrations(const std::string& path, const std::vector<Demonstration>& demos, const std::string& road_name) {
  return engine::SaveJson(path, DemosToJson(demos, road_name));
}

}  // namespace apprentice::tasks::highway
