// Parking-lot benchmarks: one plan on a preset lot (deterministic BIT* budgets, the iterations
// used and the plan's cost as counters) and one whole learning run (Abbeel & Ng projection, 20
// iterations, on the shipped "reverse" demonstrations). Targets (issue 5): a plan under 300 ms, a
// 20-iteration learning run under 15 s.
//   build-parking/bench/parking_lot_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "tasks/parking_lot/learning.h"

namespace {

using namespace apprentice::tasks::parking;

const std::string kAssets = APPRENTICE_ASSETS_DIR "/parking_lot/";

const LotPlanner& Planner(const std::string& name) {
  static std::map<std::string, std::unique_ptr<LotPlanner>> cache;
  auto& slot = cache[name];
  if (!slot) slot = std::make_unique<LotPlanner>(LoadLot(kAssets + name + ".json").value());
  return *slot;
}

// args: BIT* iterations, goal
void BM_ParkingPlanTraining(benchmark::State& state) {
  const LotPlanner& planner = Planner("training");
  PlannerOptions opt;
  opt.iterations = static_cast<int>(state.range(0));
  opt.goal = static_cast<int>(state.range(1));
  const Eigen::VectorXd c = StyleCost("nice");
  PlanResult last;
  for (auto _ : state) {
    last = planner.Plan(c, opt).value();
    benchmark::DoNotOptimize(last.cost);
  }
  state.counters["iterations_used"] = last.iterations;
  state.counters["found"] = last.status == PlanStatus::kOk;
  state.counters["cost"] = last.cost;
}
BENCHMARK(BM_ParkingPlanTraining)->Args({500, 0})->Args({1500, 0})->Args({1500, 1})->Unit(benchmark::kMillisecond);

// the same with a 0.3 s wall-clock budget on top of a generous iteration budget
void BM_ParkingPlanTimed(benchmark::State& state) {
  const LotPlanner& planner = Planner("training");
  PlannerOptions opt;
  opt.iterations = 100000;
  opt.extra_budgets = 0;
  opt.time_limit = 0.3;
  const Eigen::VectorXd c = StyleCost("nice");
  PlanResult last;
  for (auto _ : state) {
    last = planner.Plan(c, opt).value();
    benchmark::DoNotOptimize(last.cost);
  }
  state.counters["iterations_used"] = last.iterations;
  state.counters["found"] = last.status == PlanStatus::kOk;
  state.counters["cost"] = last.cost;
}
BENCHMARK(BM_ParkingPlanTimed)->Unit(benchmark::kMillisecond);

void BM_ParkingLearnReverse(benchmark::State& state) {
  const LotPlanner& training = Planner("training");
  const auto demos = LoadDemonstrations(kAssets + "demos-reverse.json", training.lot()).value();
  StyleExperimentOptions opt;  // 20 iterations, 1500 BIT* iterations per goal
  double distance = 0.0;
  for (auto _ : state) {
    const StyleReport r = LearnStyle(training, "reverse", demos, {}, opt).value();
    distance = r.distance;
  }
  state.counters["distance"] = distance;
}
BENCHMARK(BM_ParkingLearnReverse)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
