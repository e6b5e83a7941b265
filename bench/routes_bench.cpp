// Road-network benchmarks (issue 15's targets, docs/routes.md "Speed"): one exact MaxEnt gradient
// on a 170 × 170 seeded city (105,024 roads, 387,865 transitions) with 10,000 trips to 16
// destinations, horizon 40 (target < 1 s); and what a click while demonstrating a trip costs on
// the shipped city (the fastest leg, the destination posterior over its 16 drop-offs and the most
// likely rest of the trip: target < 50 ms), on the shipped city and on the 170 × 170 city.
//   build/bench/routes_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>

#include "tasks/routes/learning.h"
#include "tasks/routes/session.h"

namespace {

using namespace apprentice::tasks::routes;

struct BigCity {
  PathModel model;
  std::vector<Trip> trips;
};

const BigCity& Big() {
  static const BigCity city = [] {
    CityOptions c;
    c.columns = c.rows = 170;
    BigCity b{PathModel(GenerateCity(c)), {}};
    SimulationOptions o;
    o.trips = 10000, o.noise = 0.0;  // one backward pass per destination to simulate
    b.trips = SimulateTrips(b.model, HiddenWeights(), o);
    return b;
  }();
  return city;
}

void BM_RoutesMaxEntGradient(benchmark::State& state) {
  const BigCity& city = Big();
  const RouteObjective objective(city.model, city.trips, 40);
  Eigen::VectorXd grad;
  for (auto _ : state) benchmark::DoNotOptimize(objective.Evaluate(TimeWeights(), &grad));
  state.counters["roads"] = static_cast<double>(city.model.NumRoads());
  state.counters["transitions"] = static_cast<double>(city.model.edges().NumTransitions());
  state.counters["trips"] = static_cast<double>(city.trips.size());
}
BENCHMARK(BM_RoutesMaxEntGradient)->Unit(benchmark::kMillisecond)->UseRealTime();

// times the second click of a trip (origin, then next), the first one untimed
void TimeSecondClicks(benchmark::State& state, RoutesTask& task, int origin, int next) {
  for (auto _ : state) {
    state.PauseTiming();
    (void)task.FinishTrip(false);
    (void)task.AddWaypoint(origin);
    state.ResumeTiming();
    if (!task.AddWaypoint(next)) state.SkipWithError("the click was refused");
    benchmark::DoNotOptimize(task.posterior().data());
  }
}

// a trip started at the city's south-west corner, then one click 600 m north-east: the click is
// what is timed (its fastest leg, the posterior, the predicted rest)
void BM_RoutesPredictionAfterClick(benchmark::State& state) {
  RoutesTask task;
  const int origin = task.NearestNode({0.0f, 0.0f}), next = task.NearestNode({600.0f, 600.0f});
  TimeSecondClicks(state, task, origin, next);
  state.counters["candidates"] = static_cast<double>(task.candidates().size());
}
BENCHMARK(BM_RoutesPredictionAfterClick)->Unit(benchmark::kMillisecond);

// The 170 × 170 city (105,024 roads) in the workbench with 1,000 of the simulated trips (to its 16
// destinations), opened from files as a user would; a trip started on the first trip's route.
RoutesTask& BigTask(int* origin, int* next) {
  static RoutesTask task;
  static int o = -1, n = -1;
  if (o < 0) {
    const BigCity& city = Big();
    const std::string dir = (std::filesystem::temp_directory_path() / "apprentice-routes-bench").string();
    std::filesystem::create_directories(dir);
    std::vector<Trip> trips;  // every tenth: the simulated trips come grouped by destination
    for (size_t k = 0; k < city.trips.size(); k += 10) trips.push_back(city.trips[k]);
    if (!SaveGraph(dir + "/city.json", city.model.graph()) || !SaveTrips(dir + "/trips.json", trips, city.model.graph().name) ||
        !task.Open(dir + "/city.json") || !task.OpenDemonstrations(dir + "/trips.json"))
      std::fprintf(stderr, "routes_bench: the big city could not be written or opened in %s\n", dir.c_str());
    const Trip& t = trips.front();
    const RoadGraph& g = task.graph();
    o = g.roads[static_cast<size_t>(t.roads[1])].from, n = g.roads[static_cast<size_t>(t.roads[std::min<size_t>(4, t.roads.size() - 1)])].to;
  }
  *origin = o, *next = n;
  return task;
}

// a click on the big city with the weights unchanged since the last click (the passes toward
// the candidates reused: what a user demonstrating trip after trip waits for)
void BM_RoutesPredictionAfterClickBigCity(benchmark::State& state) {
  int origin = 0, next = 0;
  RoutesTask& task = BigTask(&origin, &next);
  TimeSecondClicks(state, task, origin, next);
  state.counters["roads"] = static_cast<double>(task.graph().roads.size());
  state.counters["candidates"] = static_cast<double>(task.candidates().size());
}
BENCHMARK(BM_RoutesPredictionAfterClickBigCity)->Unit(benchmark::kMillisecond);

// the first click after the weights changed (a learner's new iteration): the 16 backward passes
// toward the candidates are made again
void BM_RoutesFirstClickAfterNewWeightsBigCity(benchmark::State& state) {
  int origin = 0, next = 0;
  RoutesTask& task = BigTask(&origin, &next);
  double scale = 1.0;
  for (auto _ : state) {
    state.PauseTiming();
    (void)task.FinishTrip(false);
    scale = scale == 1.0 ? 1.01 : 1.0;
    task.SetWeights(scale * TimeWeights(), "bench");
    (void)task.AddWaypoint(origin);
    state.ResumeTiming();
    if (!task.AddWaypoint(next)) state.SkipWithError("the click was refused");
    benchmark::DoNotOptimize(task.posterior().data());
  }
}
BENCHMARK(BM_RoutesFirstClickAfterNewWeightsBigCity)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
