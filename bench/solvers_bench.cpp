// Solver benchmarks on the bench/ref_irl.py world ("GW-slip"): N×N grid, 4 actions,
// slip 0.3 (intended move 0.775), off-grid moves stay, reward 1 at the far corner s = S−1,
// γ = 0.99, Bellman residual 1e-6, values from zero. bench/run.sh runs the Python baseline on
// the same worlds in the same run and prints the ratios.

#include <benchmark/benchmark.h>

#include <map>
#include <memory>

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

// exact discounted occupancy (sparse LU) of the greedy policy: μ(π) for the learners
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
// issue 19's documented maximum, 4096² (16.8 M states): run alone, it takes minutes
//   build/bench/apprentice_bench --benchmark_filter='Iteration.*/4096'
BENCHMARK(BM_ValueIterationJacobi2Threads)->Arg(4096)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_ModifiedPolicyIteration)->Arg(4096)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_FiniteHorizonVisitation)->GRID_SIZES->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_DiscountedVisitationExact)->Arg(32)->Arg(64)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildGridworldMdp)->Arg(128)->Arg(512)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
