// Imitation policies at the parking lot's sizes: 16 range rays → 3 actions (discrete: left /
// straight / right; continuous: three components). The issue asks for a policy query under 1 ms
// in the control loop, and one DAgger iteration (which retrains an ensemble of 5) under 10 s.
//   build/bench/imitation_bench --benchmark_filter=Query
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "engine/imitation/policy.h"
#include "engine/rng.h"

namespace apprentice::imitation {
namespace {

constexpr int kRays = 16;
constexpr int kSamples = 2000;

// Synthetic ray readings in [0, 10] m with a label a driver might give: steer toward the side
// with more room, slow down when something is close.
Dataset RayData(bool discrete, uint64_t seed) {
  Dataset data;
  if (discrete) {
    data.actions.discrete = 3;
    data.actions.names = {"left", "straight", "right"};
  } else {
    data.actions.names = {"steer", "throttle", "brake"};
    data.actions.low = Eigen::Vector3d(-1, 0, 0);
    data.actions.high = Eigen::Vector3d(1, 1, 1);
  }
  for (int i = 0; i < kRays; ++i) data.observation_names.push_back("ray" + std::to_string(i));
  engine::Rng rng(seed);
  for (int n = 0; n < kSamples; ++n) {
    Sample s;
    s.observation.resize(kRays);
    for (int i = 0; i < kRays; ++i) s.observation[i] = 10 * rng.Uniform();
    const double left = s.observation.head(6).sum(), right = s.observation.tail(6).sum();
    const double ahead = s.observation.segment(6, 4).minCoeff();
    if (discrete) {
      s.action.index = ahead > 3 ? 1 : (left > right ? 0 : 2);
    } else {
      s.action.value = Eigen::Vector3d(std::tanh((left - right) / 10), std::min(1.0, ahead / 10), ahead < 2 ? 1.0 : 0.0);
    }
    data.samples.push_back(s);
  }
  return data;
}

const std::vector<std::string> kKinds{"tabular", "linear-softmax", "knn", "mlp"};

// Fitted once per (kind, members, discrete) and kept for the query benchmarks.
const Policy& FittedPolicy(const std::string& kind, int members, bool discrete) {
  static std::map<std::tuple<std::string, int, bool>, std::unique_ptr<Policy>> cache;
  auto& slot = cache[{kind, members, discrete}];
  if (!slot) {
    const Dataset data = RayData(discrete, 1);
    PolicySpec spec;
    spec.kind = kind;
    spec.members = members;
    slot = MakePolicy(spec, data.actions, kRays).value();
    if (!slot->Fit(data, {}).ok()) std::abort();
  }
  return *slot;
}

void BM_PolicyQuery(benchmark::State& state) {
  const std::string kind = kKinds[static_cast<size_t>(state.range(0))];
  const int members = static_cast<int>(state.range(1));
  const bool discrete = state.range(2) != 0;
  const Policy& policy = FittedPolicy(kind, members, discrete);
  state.SetLabel(kind + (members > 1 ? " ×" + std::to_string(members) : "") + (discrete ? " discrete" : " continuous"));
  const Dataset probes = RayData(discrete, 2);
  size_t i = 0;
  for (auto _ : state) {
    const Eigen::VectorXd& o = probes.samples[i++ % probes.samples.size()].observation;
    benchmark::DoNotOptimize(policy.Act(o));
    if (members > 1) benchmark::DoNotOptimize(static_cast<const EnsemblePolicy&>(policy).Doubt(o));
  }
}
BENCHMARK(BM_PolicyQuery)
    ->ArgsProduct({{0, 1, 2, 3}, {1, 5}, {1, 0}})
    ->ArgNames({"kind", "members", "discrete"})
    ->Unit(benchmark::kMicrosecond);

// One ensemble of 5 trained from scratch on 2,000 samples (the kinds' default epochs).
void BM_FitEnsemble(benchmark::State& state) {
  const std::string kind = kKinds[static_cast<size_t>(state.range(0))];
  const bool discrete = state.range(1) != 0;
  const Dataset data = RayData(discrete, 1);
  PolicySpec spec;
  spec.kind = kind;
  spec.members = 5;
  state.SetLabel(kind + " ×5" + (discrete ? " discrete" : " continuous"));
  for (auto _ : state) {
    std::unique_ptr<Policy> policy = MakePolicy(spec, data.actions, kRays).value();
    benchmark::DoNotOptimize(policy->Fit(data, {}).ok());
  }
}
BENCHMARK(BM_FitEnsemble)
    ->ArgsProduct({{0, 1, 2, 3}, {1, 0}})
    ->ArgNames({"kind", "discrete"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace apprentice::imitation

BENCHMARK_MAIN();
