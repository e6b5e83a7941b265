// Parking-lot benchmarks: one plan on a preset lot (deterministic BIT* budgets, the iterations
// used and the plan's cost as counters) and one whole learning run (Abbeel & Ng projection, 20
// iterations, on the shipped "reverse" demonstrations). Targets (issue 5): a plan under 300 ms, a
// 20-iteration learning run under 15 s.
//   build-parking/bench/parking_lot_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "tasks/parking_lot/environment.h"
#include "tasks/parking_lot/learning.h"

namespace {

using namespace apprentice::tasks::parking;

const std::string kAssets = APPRENTICE_ASSETS_DIR "/parking_lot/";

Lot LoadTrainingLot() { return LoadLot(kAssets + "training.json").value(); }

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
  opt.algorithm = PlannerAlgorithm::kBitStar;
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

// hybrid A* (the default planner, 5000 expansions) on the same two goals
void BM_ParkingPlanHybrid(benchmark::State& state) {
  const LotPlanner& planner = Planner("training");
  PlannerOptions opt;
  opt.goal = static_cast<int>(state.range(0));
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
BENCHMARK(BM_ParkingPlanHybrid)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// the same with a 0.3 s wall-clock budget on top of a generous iteration budget
void BM_ParkingPlanTimed(benchmark::State& state) {
  const LotPlanner& planner = Planner("training");
  PlannerOptions opt;
  opt.algorithm = PlannerAlgorithm::kBitStar;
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
  opt.learn_planner.algorithm = PlannerAlgorithm::kBitStar;
  double distance = 0.0;
  for (auto _ : state) {
    const StyleReport r = LearnStyle(training, "reverse", demos, {}, opt).value();
    distance = r.distance;
  }
  state.counters["distance"] = distance;
}
BENCHMARK(BM_ParkingLearnReverse)->Unit(benchmark::kSecond)->Iterations(1);

// ---- the honest comparison: BIT* and hybrid A* on the same queries ----

PlannerOptions Options(PlannerAlgorithm a) {
  PlannerOptions opt;
  opt.algorithm = a;  // BIT*: 1500 iterations (the learning budget); hybrid A*: 5000 expansions (+3 budgets without a path)
  return opt;
}

const std::vector<std::string>& CompareLots() {
  static const std::vector<std::string> kLots{"training", "training-2", "test-behind", "test-aisle", "test-angled"};
  return kLots;
}

// every goal of the training and test lots under each style's cost; one row per plan on stderr
// (the first repetition only), counters: the median and the slowest plan, successes, Σ cost
void BM_ParkingCompare(benchmark::State& state) {
  const auto algo = static_cast<PlannerAlgorithm>(state.range(0));
  static std::set<int> printed;
  std::vector<double> ms;
  double total_cost = 0.0;
  int found = 0, queries = 0;
  for (auto _ : state) {
    ms.clear();
    total_cost = 0.0;
    found = queries = 0;
    for (const std::string& name : CompareLots()) {
      const LotPlanner& planner = Planner(name);
      for (const std::string& style : StyleNames()) {
        for (int g = 0; g < static_cast<int>(planner.lot().goals.size()); ++g) {
          PlannerOptions opt = Options(algo);
          opt.goal = g;
          const PlanResult r = planner.Plan(StyleCost(style), opt).value();
          ++queries;
          ms.push_back(1e3 * r.seconds);
          if (r.status == PlanStatus::kOk) {
            ++found;
            total_cost += r.cost;
          }
          if (!printed.count(state.range(0))) {
            const double L = planner.features().scales().length;
            std::fprintf(stderr, "| %s | %s | %s %d | %.0f ms | %d | %s | %.4f | %.1f m | %.0f %% | %.0f |\n",
                         PlannerAlgorithmName(algo), style.c_str(), name.c_str(), g, 1e3 * r.seconds, r.iterations,
                         r.status == PlanStatus::kOk ? "yes" : "no", r.cost, r.features.size() ? r.features[kLength] * L : 0.0,
                         r.features.size() && r.features[kLength] > 0 ? 100.0 * r.features[kReverseLength] / r.features[kLength] : 0.0,
                         r.features.size() ? r.features[kCusps] * 10 : 0.0);
          }
        }
      }
    }
    printed.insert(static_cast<int>(state.range(0)));
  }
  std::sort(ms.begin(), ms.end());
  state.counters["median_ms"] = ms.empty() ? 0.0 : ms[ms.size() / 2];
  state.counters["max_ms"] = ms.empty() ? 0.0 : ms.back();
  state.counters["found"] = found;
  state.counters["queries"] = queries;
  state.counters["total_cost"] = total_cost;
}
BENCHMARK(BM_ParkingCompare)
    ->ArgName("planner")
    ->Arg(static_cast<int>(PlannerAlgorithm::kBitStar))
    ->Arg(static_cast<int>(PlannerAlgorithm::kHybridAStar))
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

// one whole learning run per style and planner: ‖μ_E − μ‖ in training, and the learned plan's
// reverse share and length in test-behind (the forward lap or the reverse-in)
void BM_ParkingLearnStyle(benchmark::State& state) {
  const auto algo = static_cast<PlannerAlgorithm>(state.range(0));
  const std::string style = StyleNames()[static_cast<size_t>(state.range(1))];
  const LotPlanner& training = Planner("training");
  const LotPlanner& behind = Planner("test-behind");
  const auto demos = LoadDemonstrations(kAssets + "demos-" + style + ".json", training.lot()).value();
  StyleExperimentOptions opt;  // 20 projection iterations
  opt.learn_planner = Options(algo);
  opt.test_planner = Options(algo);
  opt.test_planner.iterations = 4000;
  StyleReport r;
  for (auto _ : state) r = LearnStyle(training, style, demos, {&behind}, opt).value();
  state.SetLabel(std::string(PlannerAlgorithmName(algo)) + " " + style);
  state.counters["distance"] = r.distance;
  state.counters["mix_distance"] = r.mix_distance;
  state.counters["learn_s"] = r.seconds;
  if (r.tests[0].learned) {
    const Eigen::VectorXd& mu = r.tests[0].learned->mu;
    state.counters["behind_reverse_pct"] = mu[kLength] > 0 ? 100.0 * mu[kReverseLength] / mu[kLength] : 0.0;
    state.counters["behind_length_m"] = mu[kLength] * behind.features().scales().length;
  }
}
BENCHMARK(BM_ParkingLearnStyle)
    ->ArgNames({"planner", "style"})
    ->ArgsProduct({{static_cast<int>(PlannerAlgorithm::kBitStar), static_cast<int>(PlannerAlgorithm::kHybridAStar)}, {0, 1, 2}})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

// MMP across the two training lots (10 subgradient steps), per planner and style
void BM_ParkingLearnMmp(benchmark::State& state) {
  const auto algo = static_cast<PlannerAlgorithm>(state.range(0));
  const std::string style = StyleNames()[static_cast<size_t>(state.range(1))];
  const LotPlanner& training = Planner("training");
  const LotPlanner& training2 = Planner("training-2");
  const LotPlanner& behind = Planner("test-behind");
  std::vector<TrainingLot> lots{
      {&training, LoadDemonstrations(kAssets + "demos-" + style + ".json", training.lot()).value()},
      {&training2, LoadDemonstrations(kAssets + "demos-" + style + "-training-2.json", training2.lot()).value()}};
  StyleExperimentOptions opt;
  opt.learner = StyleLearner::kMmp;
  opt.learner_iterations = 10;
  opt.learn_planner = Options(algo);
  opt.test_planner = Options(algo);
  opt.test_planner.iterations = 4000;
  StyleReport r;
  for (auto _ : state) r = LearnStyleMmp(lots, style, {&behind}, opt).value();
  state.SetLabel(std::string(PlannerAlgorithmName(algo)) + " mmp " + style);
  state.counters["distance"] = r.distance;
  state.counters["learn_s"] = r.seconds;
  if (r.tests[0].learned) {
    const Eigen::VectorXd& mu = r.tests[0].learned->mu;
    state.counters["behind_reverse_pct"] = mu[kLength] > 0 ? 100.0 * mu[kReverseLength] / mu[kLength] : 0.0;
    state.counters["behind_length_m"] = mu[kLength] * behind.features().scales().length;
  }
}
BENCHMARK(BM_ParkingLearnMmp)
    ->ArgNames({"planner", "style"})
    ->ArgsProduct({{static_cast<int>(PlannerAlgorithm::kBitStar), static_cast<int>(PlannerAlgorithm::kHybridAStar)}, {0, 1, 2}})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

// ---- imitation capabilities (environment.h) ----

// the expert's plan at the start of an episode (the first Act after Reset: LotPlanner of the
// margin lot from the car's pose, then hybrid A* under "nice")
void BM_ParkingExpertPlan(benchmark::State& state) {
  auto env = ParkingEnvironment::Make(LoadTrainingLot(), 0).value();
  int plans = 0;
  for (auto _ : state) {
    ParkingExpert expert;
    env->Reset(0);
    benchmark::DoNotOptimize(expert.Act(*env).value().value[0]);
    plans += expert.plans();
  }
  state.counters["plans_per_act"] = static_cast<double>(plans) / state.iterations();
}
BENCHMARK(BM_ParkingExpertPlan)->Unit(benchmark::kMillisecond);

// one Act on the cached plan (pure pursuit), 30 steps into the episode
void BM_ParkingExpertAct(benchmark::State& state) {
  auto env = ParkingEnvironment::Make(LoadTrainingLot(), 0).value();
  ParkingExpert expert;
  env->Reset(0);
  for (int t = 0; t < 30; ++t) env->Step(expert.Act(*env).value());
  for (auto _ : state) benchmark::DoNotOptimize(expert.Act(*env).value().value[0]);
  state.counters["plans"] = expert.plans();
}
BENCHMARK(BM_ParkingExpertAct)->Unit(benchmark::kMicrosecond);

// one environment step (6 Box2D steps) and one observation (16 rays)
void BM_ParkingEnvironmentStep(benchmark::State& state) {
  auto env = ParkingEnvironment::Make(LoadTrainingLot(), 0).value();
  CarControls c;
  c.throttle = 0.3;
  c.steer = 0.2;
  const auto action = ParkingEnvironment::ToAction(c);
  for (auto _ : state) {
    if (env->steps() >= 100) {
      state.PauseTiming();
      env->Reset(0);
      state.ResumeTiming();
    }
    env->Step(action);
    benchmark::DoNotOptimize(env->Observe()[0]);
  }
}
BENCHMARK(BM_ParkingEnvironmentStep)->Unit(benchmark::kMicrosecond);

// Clone after `range(0)` steps (it replays them)
void BM_ParkingEnvironmentClone(benchmark::State& state) {
  auto env = ParkingEnvironment::Make(LoadTrainingLot(), 0).value();
  ParkingExpert expert;
  env->Reset(0);
  for (int t = 0; t < state.range(0) && !env->done(); ++t) env->Step(expert.Act(*env).value());
  for (auto _ : state) benchmark::DoNotOptimize(env->Clone()->StateDigest());
  state.counters["steps"] = env->steps();
}
BENCHMARK(BM_ParkingEnvironmentClone)->Arg(0)->Arg(150)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
