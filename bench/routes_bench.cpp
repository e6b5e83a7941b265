// Road-network benchmarks (issue 15's targets, docs/routes.md "Speed"): one exact MaxEnt gradient
// on a 170 × 170 seeded city (105,024 roads, 387,865 transitions) with 10,000 trips to 16
// destinations, horizon 40 (target < 1 s); and what a click while demonstrating a trip costs on
// the shipped city (the fastest leg, the destination posterior over its 16 drop-offs and the most
// likely rest of the trip: target < 50 ms).
//   build/bench/routes_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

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

// a trip started at the city's south-west corner, then one click 600 m north-east: the click is
// what is timed (its fastest leg, the posterior, the predicted rest)
void BM_RoutesPredictionAfterClick(benchmark::State& state) {
  RoutesTask task;
  const int origin = task.NearestNode({0.0f, 0.0f}), next = task.NearestNode({600.0f, 600.0f});
  for (auto _ : state) {
    state.PauseTiming();
    (void)task.FinishTrip(false);
    (void)task.AddWaypoint(origin);
    state.ResumeTiming();
    if (!task.AddWaypoint(next)) state.SkipWithError("the click was refused");
    benchmark::DoNotOptimize(task.posterior().data());
  }
  state.counters["candidates"] = static_cast<double>(task.candidates().size());
}
BENCHMARK(BM_RoutesPredictionAfterClick)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
