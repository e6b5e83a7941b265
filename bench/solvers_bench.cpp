// Solver benchmarks on the bench/ref_irl.py world ("GW-slip"): N×N grid, 4 actions,
// slip 0.3 (intended move 0.775), off-grid moves stay, reward 1 at the far corner s = S−1,
// γ = 0.99, Bellman residual 1e-6, values from zero. bench/run.sh runs the Python baseline on
// the same worlds in the same run and prints the ratios.

#include <benchmark/benchmark.h>

#include <Eigen/SparseLU>
#include <map>
#include <memory>
#ifdef APPRENTICE_BENCH_UMFPACK
#include <Eigen/UmfPackSupport>
#endif

#include "engine/linear_solve.h"
#include "engine/solvers.h"
#include "engine/visitation.h"
#include "tasks/gridworld/gridworld.h"

namespace {

using namespace apprentice;

struct Problem {
  engine::TabularMdp mdp;
  engine::Reward reward;
};

const Problem& GetProblem(int n) {
  static std::map<int, std::unique_ptr<Problem>> cache;
  auto& slot = cache[n];
  if (!slot) {
    tasks::gridworld::GridWorld w;
    w.width = w.height = n;
    w.slip = 0.3;
    w.gamma = 0.99;
    slot = std::make_unique<Problem>();
    slot->mdp = tasks::gridworld::BuildMdp(w).value();
    slot->reward.state = Eigen::VectorXd::Zero(n * n);
    slot->reward.state[n * n - 1] = 1.0;
  }
  return *slot;
}

void Report(benchmark::State& state, const engine::TabularMdp& mdp, int sweeps) {
  state.counters["states"] = mdp.num_states();
  state.counters["sweeps"] = sweeps;
  state.counters["ms_per_sweep"] = benchmark::Counter(
      sweeps * 1e-3, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["model_MB"] = mdp.transitions.MemoryBytes() / 1e6;
}

void ValueIteration(benchmark::State& state, engine::SweepOrder order, int threads) {
  const Problem& p = GetProblem(static_cast<int>(state.range(0)));
  engine::ValueIterationOptions o;
  o.tolerance = 1e-6;
  o.order = order;
  o.threads = threads;
  int sweeps = 0;
  for (auto _ : state) {
    auto vi = engine::SolveValueIteration(p.mdp, p.reward, o);
    sweeps = vi.sweeps;
    benchmark::DoNotOptimize(vi.values.data());
  }
  Report(state, p.mdp, sweeps);
}

void BM_ValueIterationJacobi(benchmark::State& s) { ValueIteration(s, engine::SweepOrder::kJacobi, 1); }
void BM_ValueIterationJacobi2Threads(benchmark::State& s) {
  ValueIteration(s, engine::SweepOrder::kJacobi, 2);
}
void BM_ValueIterationGaussSeidel(benchmark::State& s) {
  ValueIteration(s, engine::SweepOrder::kGaussSeidel, 1);
}

void SoftValueIteration(benchmark::State& state, int threads) {
  const Problem& p = GetProblem(static_cast<int>(state.range(0)));
  engine::ValueIterationOptions o;
  o.tolerance = 1e-6;
  o.threads = threads;
  int sweeps = 0;
  for (auto _ : state) {
    auto soft = engine::SolveSoftValueIteration(p.mdp, p.reward, o);
    sweeps = soft.sweeps;
    benchmark::DoNotOptimize(soft.values.data());
  }
  Report(state, p.mdp, sweeps);
}
void BM_SoftValueIteration(benchmark::State& s) { SoftValueIteration(s, 1); }
void BM_SoftValueIteration2Threads(benchmark::State& s) { SoftValueIteration(s, 2); }

// Policy iteration with value iteration's stopping rule (residual 1e-6), cold (π_0 greedy on
// V = 0): exact evaluations by sparse LU (the pattern analysed once per solve), by BiCGSTAB, or
// modified policy iteration's 30 sweeps per evaluation
void PolicyIteration(benchmark::State& state, engine::PolicyEvaluation evaluation) {
  const Problem& p = GetProblem(static_cast<int>(state.range(0)));
  engine::ModifiedPolicyIterationOptions o;
  o.tolerance = 1e-6;
  o.evaluation = evaluation;
  int improvements = 0;
  for (auto _ : state) {
    auto pi = engine::SolveModifiedPolicyIteration(p.mdp, p.reward, o);
    if (!pi.converged) state.SkipWithError("not converged");
    improvements = pi.improvements;
    benchmark::DoNotOptimize(pi.values.data());
  }
  state.counters["states"] = p.mdp.num_states();
  state.counters["evaluations"] = improvements;
}
void BM_PolicyIterationSparseLU(benchmark::State& s) { PolicyIteration(s, engine::PolicyEvaluation::kSparseLU); }
void BM_PolicyIterationBiCGSTAB(benchmark::State& s) { PolicyIteration(s, engine::PolicyEvaluation::kIterative); }
void BM_ModifiedPolicyIteration(benchmark::State& s) { PolicyIteration(s, engine::PolicyEvaluation::kSweeps); }

// One exact policy evaluation (I − γP_π) V = R_π of value iteration's greedy policy (residual
// 1e-4) on GW-slip: Eigen's sparse LU (COLAMD, what EvaluatePolicy used before 2026-12-22),
// SuiteSparse's UMFPACK when the bench was built with it (libsuitesparse-dev; not a dependency of
// the product), and SolveSparse (BiCGSTAB–SGS to 1e-14 or round-off, what EvaluatePolicy uses).
struct Evaluation {
  Eigen::SparseMatrix<double, Eigen::RowMajor> system;
  Eigen::VectorXd rhs;
};
const Evaluation& GetEvaluation(int n) {
  static std::map<int, std::unique_ptr<Evaluation>> cache;
  auto& slot = cache[n];
  if (!slot) {
    const Problem& p = GetProblem(n);
    engine::ValueIterationOptions o;
    o.tolerance = 1e-4;
    o.threads = 2;
    const engine::Policy greedy = engine::SolveValueIteration(p.mdp, p.reward, o).greedy;
    slot = std::make_unique<Evaluation>(Evaluation{engine::PolicySystem(p.mdp, greedy), p.reward.state});
  }
  return *slot;
}
void BM_PolicyEvaluationSparseLU(benchmark::State& state) {
  const Evaluation& e = GetEvaluation(static_cast<int>(state.range(0)));
  const Eigen::SparseMatrix<double> m = e.system;
  for (auto _ : state) {
    Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu(m);
    Eigen::VectorXd v = lu.solve(e.rhs);
    benchmark::DoNotOptimize(v.data());
  }
}
#ifdef APPRENTICE_BENCH_UMFPACK
void BM_PolicyEvaluationUmfPack(benchmark::State& state) {
  const Evaluation& e = GetEvaluation(static_cast<int>(state.range(0)));
  const Eigen::SparseMatrix<double> m = e.system;
  for (auto _ : state) {
    Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu(m);
    Eigen::VectorXd v = lu.solve(e.rhs);
    benchmark::DoNotOptimize(v.data());
  }
}
#endif
void BM_PolicyEvaluationSolveSparse(benchmark::State& state) {
  const Evaluation& e = GetEvaluation(static_cast<int>(state.range(0)));
  engine::SparseSolveStats stats;
  for (auto _ : state) {
    Eigen::VectorXd v = engine::SolveSparse(e.system, e.rhs, Eigen::VectorXd(), 1e-14, false, &stats).value();
    benchmark::DoNotOptimize(v.data());
  }
  state.counters["iterations"] = stats.iterations;
  state.counters["direct"] = stats.direct;
}

// the certified expert of `learn --expert exact` and `reproduce`: policy iteration from value
// iteration's greedy policy, every evaluation to round-off
void CertifiedPolicyIteration(benchmark::State& state, const engine::TabularMdp& mdp, const engine::Reward& reward) {
  int improvements = 0;
  for (auto _ : state) {
    auto pi = engine::SolvePolicyIteration(mdp, reward).value();
    improvements = pi.improvements;
    benchmark::DoNotOptimize(pi.values.data());
  }
  state.counters["improvements"] = improvements;
}
void BM_CertifiedPolicyIteration(benchmark::State& state) {
  const Problem& p = GetProblem(static_cast<int>(state.range(0)));
  CertifiedPolicyIteration(state, p.mdp, p.reward);
}
// the same on the Abbeel & Ng world of that size (seed 0, 16-cell macro cells, the CLI's defaults)
void BM_CertifiedPolicyIterationAbbeelNg(benchmark::State& state) {
  const tasks::gridworld::GridWorld world = tasks::gridworld::AbbeelNgWorld(0, static_cast<int>(state.range(0)));
  const engine::TabularMdp mdp = tasks::gridworld::BuildMdp(world).value();
  CertifiedPolicyIteration(state, mdp, engine::LinearReward(mdp, world.true_weights));
}

// the forward pass of MaxEnt IRL: 2N steps of D_{t+1} = P_πᵀ D_t under a stochastic policy
void BM_FiniteHorizonVisitation(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Problem& p = GetProblem(n);
  const engine::Policy pi = engine::Policy::Uniform(n * n, 4);
  for (auto _ : state) {
    Eigen::VectorXd d = engine::FiniteHorizonStateVisitation(p.mdp, pi, 2 * n);
    benchmark::DoNotOptimize(d.data());
  }
  state.counters["steps"] = 2 * n;
}

// exact discounted occupancy (SolveSparse to round-off) of the greedy policy: μ(π) for the learners
void BM_DiscountedVisitationExact(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Problem& p = GetProblem(n);
  const engine::Policy pi = engine::SolveValueIteration(p.mdp, p.reward).greedy;
  for (auto _ : state) {
    auto d = engine::DiscountedStateVisitation(p.mdp, pi);
    benchmark::DoNotOptimize(d->data());
  }
}

void BM_BuildGridworldMdp(benchmark::State& state) {
  tasks::gridworld::GridWorld w;
  w.width = w.height = static_cast<int>(state.range(0));
  w.slip = 0.3;
  for (auto _ : state) {
    auto mdp = tasks::gridworld::BuildMdp(w);
    benchmark::DoNotOptimize(mdp.ok());
  }
}

#define GRID_SIZES Arg(32)->Arg(64)->Arg(128)->Arg(256)->Arg(512)
BENCHMARK(BM_ValueIterationJacobi)->GRID_SIZES->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_ValueIterationJacobi2Threads)->GRID_SIZES->Unit(benchmark::kMillisecond)->MinTime(0.5)->UseRealTime();
BENCHMARK(BM_ValueIterationGaussSeidel)->GRID_SIZES->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_SoftValueIteration)->GRID_SIZES->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_SoftValueIteration2Threads)->GRID_SIZES->Unit(benchmark::kMillisecond)->MinTime(0.5)->UseRealTime();
BENCHMARK(BM_PolicyIterationSparseLU)->Arg(32)->Arg(64)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_PolicyIterationBiCGSTAB)->Arg(32)->Arg(64)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_ModifiedPolicyIteration)->Arg(32)->Arg(64)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond)->MinTime(0.5);
// the largest world a scenario may hold, 1024² (2²⁰ states; issue 19): run alone, about a minute
//   build/bench/apprentice_bench --benchmark_filter='/1024'
BENCHMARK(BM_ValueIterationJacobi2Threads)->Arg(1024)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_PolicyEvaluationSparseLU)->Arg(128)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_PolicyEvaluationSparseLU)->Arg(1024)->Unit(benchmark::kMillisecond)->Iterations(1);
#ifdef APPRENTICE_BENCH_UMFPACK
BENCHMARK(BM_PolicyEvaluationUmfPack)->Arg(128)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_PolicyEvaluationUmfPack)->Arg(1024)->Unit(benchmark::kMillisecond)->Iterations(1);
#endif
BENCHMARK(BM_PolicyEvaluationSolveSparse)->Arg(128)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_PolicyEvaluationSolveSparse)->Arg(1024)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_CertifiedPolicyIteration)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_CertifiedPolicyIteration)->Arg(1024)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_CertifiedPolicyIterationAbbeelNg)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_CertifiedPolicyIterationAbbeelNg)->Arg(1024)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_FiniteHorizonVisitation)->GRID_SIZES->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_DiscountedVisitationExact)->Arg(32)->Arg(64)->Arg(128)->Arg(256)->Arg(1024)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildGridworldMdp)->Arg(128)->Arg(512)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
