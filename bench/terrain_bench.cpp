// The terrain's speed targets: foothold features on a 256² map (< 50 ms), one body plan
// (< 100 ms), one learning run (< 10 s). Run: build/bench/terrain_bench --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include "tasks/terrain/hal.h"
#include "tasks/terrain/presets.h"

namespace tr = apprentice::tasks::terrain;

namespace {
const std::string kAssets = APPRENTICE_ASSETS_DIR "/terrain";

const tr::TerrainModel& Training() {
  static const tr::TerrainModel m = tr::TerrainModel::Build(*tr::LoadTerrain(kAssets + "/training.json"));
  return m;
}
}  // namespace

// every foothold feature (25) for every cell of a 256 × 256 map, plus the body lattice
static void BM_FootholdFeatures256(benchmark::State& state) {
  const tr::HeightMap map = *tr::LoadTerrain(kAssets + "/test-mixed.json");
  for (auto _ : state) {
    tr::FootholdFeatures f = tr::ComputeFootholdFeatures(map);
    benchmark::DoNotOptimize(f.psi.data());
  }
}
BENCHMARK(BM_FootholdFeatures256)->Unit(benchmark::kMillisecond);

static void BM_BodyGrid256(benchmark::State& state) {
  const tr::TerrainModel& m = Training();
  for (auto _ : state) {
    tr::BodyGrid g = tr::ComputeBodyGrid(m.map, m.features);
    benchmark::DoNotOptimize(g.phi.data());
  }
}
BENCHMARK(BM_BodyGrid256)->Unit(benchmark::kMillisecond);

// one body plan across the board under learned-like weights (cell costs included)
static void BM_BodyPlan(benchmark::State& state) {
  const tr::TerrainModel& m = Training();
  Eigen::VectorXd w = tr::FlatWeights();
  w[tr::kEdge4] = 1.0;
  w[tr::kRough3] = 1.0;
  w[tr::kTurn] = 0.05;
  for (auto _ : state) {
    auto plan = tr::PlanBodyPath(m.grid, tr::CellCosts(m.grid, w), w[tr::kTurn], m.grid.CellOf({0.3, 0.5}),
                                 m.grid.CellOf({4.8, 4.6}));
    benchmark::DoNotOptimize(plan->cost);
  }
}
BENCHMARK(BM_BodyPlan)->Unit(benchmark::kMillisecond);

// one learning run: 150 iterations of the hierarchical learner on the training board
static void BM_LearningRun(benchmark::State& state) {
  const tr::TerrainModel& m = Training();
  const tr::Demonstration demo = *tr::LoadDemonstration(kAssets + "/training-demo.json", m.map);
  for (auto _ : state) {
    auto w = tr::LearnVariant(m, demo, tr::HalVariant::kHierarchical, 150);
    benchmark::DoNotOptimize(w->data());
  }
}
BENCHMARK(BM_LearningRun)->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();
