// Highway benchmarks (issue 14's targets): the simulator headless (≥ 100× real time: two minutes
// of simulated driving, 1,200 steps, in under 1.2 s; the counter `x_real_time`), and one learner
// iteration (projection's Step: the warm-started policy-iteration solve on the 29,376-state MDP and
// its exact μ) plus the evaluation of its policy by simulation (1,200 steps): under 200 ms.
//   build/bench/highway_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <Eigen/IterativeLinearSolvers>

#include "engine/linear_solve.h"
#include "engine/learners/tabular_planner.h"
#include "engine/solvers.h"
#include "tasks/highway/drivers.h"
#include "tasks/highway/learning.h"
#include "tasks/highway/mdp.h"

namespace {

using namespace apprentice::tasks::highway;
namespace ln = apprentice::learners;

const Road& TrainingRoad() {
  static const Road road = LoadRoad(APPRENTICE_ASSETS_DIR "/highway/training.json").value();
  return road;
}

// two minutes of the nice scripted driver (the heaviest: it looks at every car each step)
void BM_HighwaySimulateTwoMinutes(benchmark::State& state) {
  uint64_t seed = 1;
  for (auto _ : state) {
    Simulator sim(TrainingRoad().traffic, seed++);
    for (int t = 0; t < kDefaultSteps; ++t) sim.Step(*StyleAction("nice", sim));
    benchmark::DoNotOptimize(sim.Digest());
  }
  state.counters["x_real_time"] = benchmark::Counter(120.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_HighwaySimulateTwoMinutes)->Unit(benchmark::kMillisecond);

// one projection iteration on the nice demonstration, then its policy simulated for 1,200 steps
void BM_HighwayLearnerIteration(benchmark::State& state) {
  static const auto mdp = std::make_shared<const apprentice::engine::TabularMdp>(BuildHighwayMdp(TrainingRoad().traffic).value());
  const Demonstration demo = RecordStyle("nice", TrainingRoad()).value();
  const ln::LearnerInfo& info = *ln::FindLearner("projection");
  ln::ParamValues params = ln::DefaultParams(info);
  params["iterations"] = 100000;
  params["epsilon"] = 1e-15;
  ln::BuiltRun built = BuildHighwayRun(TrainingRoad(), {demo}, mdp, info, params, 1).value();
  (void)built.learner->Step({});  // π(0) and the first solve: cold
  (void)built.learner->Step({});
  double evaluations = 0;
  for (auto _ : state) {
    auto record = built.learner->Step({});
    if (!record) {
      state.SkipWithError(record.error().message.c_str());
      break;
    }
    evaluations += (*record)->planner.sweeps;
    const ln::LearnedResult learned = built.learner->Learned();
    const SimulatedDriver driver = SimulatePolicy(*learned.policies.back(), demo.traffic, demo.seed, kDefaultSteps);
    benchmark::DoNotOptimize(driver.mu.sum());
  }
  state.counters["evaluations"] = benchmark::Counter(evaluations, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_HighwayLearnerIteration)->Unit(benchmark::kMillisecond)->Iterations(10);

// a nice-ish driver's policy system on the 29,376-state MDP: m = I − γP_π, its reward r_π (the
// evaluation's right-hand side) and the start distribution D (the occupancy's)
struct EvaluationSystem {
  Eigen::SparseMatrix<double, Eigen::RowMajor> m;
  Eigen::VectorXd reward, start;
};
const EvaluationSystem& NiceDriverSystem() {
  static const EvaluationSystem system = [] {
    const auto mdp = BuildHighwayMdp(TrainingRoad().traffic).value();
    Eigen::VectorXd w = Eigen::VectorXd::Zero(kNumFeatures);
    w[kCollisionFeature] = -1.0;
    w[3] = 0.3;  // the right lane
    w[2] = 0.1;
    ln::TabularPlanner planner(mdp);
    const ln::BestResponse best = planner.Solve(w, {}).value();
    const apprentice::engine::Reward r = apprentice::engine::LinearReward(mdp, w);
    EvaluationSystem out{apprentice::engine::PolicySystem(mdp, *best.policy), Eigen::VectorXd(mdp.num_states()), mdp.initial};
    for (int s = 0; s < mdp.num_states(); ++s) out.reward[s] = r.At(s, best.policy->Action(s), kNumActions);
    return out;
  }();
  return system;
}

// one exact evaluation (I − γP_π)V = r_π to a relative residual of 1e-13 from V = 0, by Eigen's
// BiCGSTAB with the diagonal (Jacobi) preconditioner or with an incomplete LU (IncompleteLUT, its
// factorisation included): the baselines of the next benchmark
template <typename Preconditioner>
void BM_HighwayPolicyEvaluation(benchmark::State& state) {
  const EvaluationSystem& system = NiceDriverSystem();
  int iterations = 0;
  for (auto _ : state) {
    Eigen::BiCGSTAB<Eigen::SparseMatrix<double, Eigen::RowMajor>, Preconditioner> solver;
    solver.setTolerance(1e-13);
    if constexpr (std::is_same_v<Preconditioner, Eigen::IncompleteLUT<double>>) {
      solver.preconditioner().setDroptol(1e-2);  // a cheap incomplete factor: fill ≤ 2× a row
      solver.preconditioner().setFillfactor(2);
    }
    solver.compute(system.m);
    Eigen::VectorXd v = solver.solve(system.reward);
    iterations = static_cast<int>(solver.iterations());
    benchmark::DoNotOptimize(v.data());
  }
  state.counters["bicgstab_iterations"] = iterations;
}
BENCHMARK(BM_HighwayPolicyEvaluation<Eigen::DiagonalPreconditioner<double>>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HighwayPolicyEvaluation<Eigen::IncompleteLUT<double>>)->Unit(benchmark::kMillisecond);

// the same evaluation (and, with argument 1, the transposed occupancy system (I − γP_πᵀ)d = D)
// by the planners' own solver, apprentice::engine::SolveSparse: BiCGSTAB split-preconditioned by symmetric
// Gauss–Seidel in Eisenstat's form, stopped on the true residual (engine/linear_solve.cpp)
void BM_HighwayPolicyEvaluationSolveSparse(benchmark::State& state) {
  const bool transpose = state.range(0) != 0;
  const EvaluationSystem& system = NiceDriverSystem();
  const Eigen::VectorXd& rhs = transpose ? system.start : system.reward;
  apprentice::engine::SparseSolveStats stats;
  for (auto _ : state) {
    Eigen::VectorXd v = apprentice::engine::SolveSparse(system.m, rhs, Eigen::VectorXd(), 1e-13, transpose, &stats).value();
    benchmark::DoNotOptimize(v.data());
  }
  state.counters["bicgstab_iterations"] = stats.iterations;
  state.counters["direct"] = stats.direct;
}
BENCHMARK(BM_HighwayPolicyEvaluationSolveSparse)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// one MaxEnt / MaxCausalEnt gradient step on the nice demonstration (the highway's defaults:
// HighwayLearners), then its soft policy simulated for 1,200 steps
void BM_HighwayMaxEntIteration(benchmark::State& state, const char* id) {
  static const auto mdp = std::make_shared<const apprentice::engine::TabularMdp>(BuildHighwayMdp(TrainingRoad().traffic).value());
  const Demonstration demo = RecordStyle("nice", TrainingRoad()).value();
  ln::LearnerInfo info;
  for (const ln::LearnerInfo& l : HighwayLearners())
    if (l.id == id) info = l;
  ln::ParamValues params = ln::DefaultParams(info);
  params["iterations"] = 100000;
  params["epsilon"] = 1e-15;
  ln::BuiltRun built = BuildHighwayRun(TrainingRoad(), {demo}, mdp, info, params, 1).value();
  (void)built.learner->Step({});  // the first solve: cold
  for (auto _ : state) {
    auto record = built.learner->Step({});
    if (!record) {
      state.SkipWithError(record.error().message.c_str());
      break;
    }
    const ln::LearnedResult learned = built.learner->Learned();
    const SimulatedDriver driver = SimulatePolicy(*learned.policies.back(), demo.traffic, demo.seed, kDefaultSteps);
    benchmark::DoNotOptimize(driver.mu.sum());
  }
}
BENCHMARK_CAPTURE(BM_HighwayMaxEntIteration, maxcausalent, "maxcausalent")->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK_CAPTURE(BM_HighwayMaxEntIteration, maxent, "maxent")->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();

