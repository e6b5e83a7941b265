// Helicopter benchmarks (issue 16's speed targets, docs/helicopter.md): the Riccati pass of the
// time-varying LQR on the learned model over the flip's target (404 steps, ≈ 4 s at 100 Hz;
// target: a solve over 3 s under 100 ms), one step of the receding iLQR in the Box2D simulator
// (100 Hz in the loop), an iLQR solve over 3 s (300 steps; the 100 ms), and the DTW barycentre of the five flip flights.
//   build/bench/helicopter_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include "tasks/helicopter/ilqr.h"
#include "tasks/helicopter/learning.h"

namespace {

using namespace apprentice::tasks::helicopter;

const std::vector<Flight>& FlipFlights() {
  static const std::vector<Flight> f = LoadFlights(APPRENTICE_ASSETS_DIR "/helicopter/flights-flip.json").value();
  return f;
}

const Apprenticeship& Flip() {
  static const Apprenticeship a = [] {
    Airfield field;
    field.manoeuvre = "flip";
    return LearnManoeuvre(FlipFlights(), field).value();
  }();
  return a;
}

void BM_HelicopterLqrSolveFlip(benchmark::State& state) {
  const Apprenticeship& a = Flip();
  for (auto _ : state) {
    auto c = TrackingController::Solve(a.model, a.target, a.reward, Vehicle{});
    benchmark::DoNotOptimize(c.ok());
  }
  state.counters["steps"] = a.target.Size();
}
BENCHMARK(BM_HelicopterLqrSolveFlip)->Unit(benchmark::kMillisecond);

// iLQR over 3 s at 100 Hz (300 steps) of the flip's target, from its first state, started from
// the target's mean controls (a cold start), to convergence (at most 30 iterations).
void BM_HelicopterIlqrSolve300Steps(benchmark::State& state) {
  const Apprenticeship& a = Flip();
  const LearnedStepModel model(a.model);
  const TrackingCost cost = WindowCost(a.target, a.reward, 0, 300);
  const std::vector<Controls> init(a.target.controls.begin(), a.target.controls.begin() + 300);
  IlqrOptions options;
  const Vehicle vehicle;
  options.limits = &vehicle;
  int iterations = 0;
  for (auto _ : state) {
    const IlqrSolution s = SolveIlqr(model, cost, a.target.states.front(), init, options);
    iterations = s.iterations;
    benchmark::DoNotOptimize(s.cost);
  }
  state.counters["iterations"] = iterations;
}
BENCHMARK(BM_HelicopterIlqrSolve300Steps)->Unit(benchmark::kMillisecond);

// one step of the workbench's loop: the receding-horizon iLQR (a re-plan every 5th step, its
// feedback law in between) and one Box2D step, averaged over the flip
void BM_HelicopterControllerStepInSim(benchmark::State& state) {
  const Apprenticeship& a = Flip();
  RecedingController controller = a.Controller();
  Simulator sim(Vehicle{}, a.target.states.front(), Gusts{0.6, 1.0}, 1);
  int t = 0;
  for (auto _ : state) {
    sim.Step(controller.Act(t, sim.state()));
    if (++t == a.target.Size() || sim.crashed()) sim = Simulator(Vehicle{}, a.target.states.front(), Gusts{0.6, 1.0}, 1), t = 0;
  }
}
BENCHMARK(BM_HelicopterControllerStepInSim)->Unit(benchmark::kMicrosecond);

void BM_HelicopterIntendedTrajectoryFlip(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(LearnIntendedTrajectory(FlipFlights()).ok());
}
BENCHMARK(BM_HelicopterIntendedTrajectoryFlip)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
