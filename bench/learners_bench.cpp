// Learner benchmarks on the 128² Abbeel & Ng world and the ref_irl.py MaxEnt problem.
//
//   build-learners/bench/learners_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//
// BM_RefIrlPy runs /usr/bin/python3 bench/ref_irl.py in the same process run (path from
// APPRENTICE_REF_IRL, default bench/ref_irl.py in the checkout) and reports its median iteration time.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>

#include "engine/learners/abbeel_ng.h"
#include "engine/learners/maxent.h"
#include "engine/learners/mmp.h"
#include "engine/learners/mwal.h"
#include "engine/learners/tabular_planner.h"
#include "engine/solvers.h"
#include "engine/trajectory.h"
#include "engine/visitation.h"
#include "tasks/gridworld/gridworld.h"

namespace {

using namespace apprentice;
namespace gw = tasks::gridworld;
namespace ln = learners;

// ---- the 128² Abbeel & Ng world, exact scaled μ_E ----
struct AbbeelNg {
  gw::GridWorld grid;
  engine::TabularMdp mdp;
  Eigen::VectorXd mu_expert;
  std::vector<engine::Trajectory> demos;
};

const AbbeelNg& World128() {
  static const AbbeelNg w = [] {
    AbbeelNg a;
    a.grid = gw::AbbeelNgWorld(1, 128, 16);
    a.mdp = gw::BuildMdp(a.grid).value();
    engine::ValueIterationOptions o;
    o.tolerance = 1e-10;
    const auto vi = engine::SolveValueIteration(a.mdp, engine::LinearReward(a.mdp, a.grid.true_weights), o);
    a.mu_expert = engine::FeatureExpectations(a.mdp, vi.greedy).value() * (1.0 - a.mdp.gamma);
    a.demos = engine::SampleTrajectories(a.mdp, vi.greedy, 50, 256, 3);
    return a;
  }();
  return w;
}

void RunLearner(benchmark::State& state, const std::function<std::unique_ptr<ln::Learner>(ln::Planner&)>& make) {
  const AbbeelNg& w = World128();
  size_t iterations = 0;
  for (auto _ : state) {
    ln::TabularPlanner planner(w.mdp);
    auto learner = make(planner);
    if (!ln::RunToCompletion(*learner, {}).ok()) state.SkipWithError("the learner failed");
    iterations = learner->History().size();
  }
  state.counters["iterations"] = static_cast<double>(iterations);
  state.counters["per_iteration_s"] = benchmark::Counter(
      static_cast<double>(iterations), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_Projection128_Run30(benchmark::State& state) {
  RunLearner(state, [](ln::Planner& p) {
    ln::AbbeelNgOptions o;
    o.method = ln::AbbeelNgMethod::kProjection;
    o.epsilon = 1e-9;
    o.max_iterations = 30;
    return std::unique_ptr<ln::Learner>(ln::AbbeelNgLearner::Create(p, World128().mu_expert, o).value());
  });
}
BENCHMARK(BM_Projection128_Run30)->Unit(benchmark::kSecond)->Iterations(1);

void BM_MaxMargin128_Run30(benchmark::State& state) {
  RunLearner(state, [](ln::Planner& p) {
    ln::AbbeelNgOptions o;
    o.method = ln::AbbeelNgMethod::kMaxMargin;
    o.epsilon = 1e-9;
    o.max_iterations = 30;
    return std::unique_ptr<ln::Learner>(ln::AbbeelNgLearner::Create(p, World128().mu_expert, o).value());
  });
}
BENCHMARK(BM_MaxMargin128_Run30)->Unit(benchmark::kSecond)->Iterations(1);

void BM_Mwal128_Run30(benchmark::State& state) {
  RunLearner(state, [](ln::Planner& p) {
    ln::MwalOptions o;
    o.iterations = 30;
    return std::unique_ptr<ln::Learner>(ln::MwalLearner::Create(p, World128().mu_expert, o).value());
  });
}
BENCHMARK(BM_Mwal128_Run30)->Unit(benchmark::kSecond)->Iterations(1);

void BM_Mmp128_Run30(benchmark::State& state) {
  RunLearner(state, [](ln::Planner& p) {
    const AbbeelNg& w = World128();
    ln::MmpOptions o;
    o.rate = 5.0;
    o.max_iterations = 30;
    return std::unique_ptr<ln::Learner>(
        ln::MmpLearner::Create({{&p, w.mu_expert, ln::OffPathLoss(w.mdp.num_states(), w.demos), 1.0}}, o).value());
  });
}
BENCHMARK(BM_Mmp128_Run30)->Unit(benchmark::kSecond)->Iterations(1);

void BM_MaxCausalEnt128_AbbeelNg_Run10(benchmark::State& state) {
  RunLearner(state, [](ln::Planner&) {
    ln::MaxEntOptions o;
    o.variant = ln::MaxEntVariant::kMaxCausalEnt;
    o.max_iterations = 10;
    return std::unique_ptr<ln::Learner>(ln::MaxEntLearner::Create(World128().mdp, World128().demos, o).value());
  });
}
BENCHMARK(BM_MaxCausalEnt128_AbbeelNg_Run10)->Unit(benchmark::kSecond)->Iterations(1);

void BM_MaxEnt2008_128_Horizon256_Run3(benchmark::State& state) {
  RunLearner(state, [](ln::Planner&) {
    ln::MaxEntOptions o;
    o.variant = ln::MaxEntVariant::kMaxEnt;
    o.horizon = 256;
    o.max_iterations = 3;
    return std::unique_ptr<ln::Learner>(ln::MaxEntLearner::Create(World128().mdp, World128().demos, o).value());
  });
}
BENCHMARK(BM_MaxEnt2008_128_Horizon256_Run3)->Unit(benchmark::kSecond)->Iterations(1);

// ---- 512²: one Abbeel & Ng iteration (projection, the first RL call) and one causal MaxEnt
// iteration, 32 × 32 macro-cells of 16 × 16 (k = 1024) ----
const AbbeelNg& World512() {
  static const AbbeelNg w = [] {
    AbbeelNg a;
    a.grid = gw::AbbeelNgWorld(1, 512, 16);
    a.mdp = gw::BuildMdp(a.grid).value();
    ln::TabularPlanner expert(a.mdp);
    const auto br = expert.Solve(a.grid.true_weights, {}).value();
    a.mu_expert = br.mu;
    a.demos = engine::SampleTrajectories(a.mdp, *br.policy, 50, 512, 3);
    return a;
  }();
  return w;
}

void BM_Projection512_FirstIteration(benchmark::State& state) {
  const AbbeelNg& w = World512();
  for (auto _ : state) {
    state.PauseTiming();
    ln::TabularPlanner planner(w.mdp);
    ln::AbbeelNgOptions o;
    o.epsilon = 1e-9;
    auto learner = ln::AbbeelNgLearner::Create(planner, w.mu_expert, o).value();
    if (!learner->Step({}).ok()) state.SkipWithError("π(0) failed");
    state.ResumeTiming();
    auto rec = learner->Step({});
    if (!rec.ok()) state.SkipWithError("step failed");
    else state.counters["evaluations"] = (*rec)->planner.sweeps;
  }
}
BENCHMARK(BM_Projection512_FirstIteration)->Unit(benchmark::kSecond)->Iterations(1);

void BM_MaxCausalEnt512_FirstIteration(benchmark::State& state) {
  const AbbeelNg& w = World512();
  for (auto _ : state) {
    state.PauseTiming();
    ln::MaxEntOptions o;
    auto learner = ln::MaxEntLearner::Create(w.mdp, w.demos, o).value();
    state.ResumeTiming();
    auto rec = learner->Step({});
    if (!rec.ok()) state.SkipWithError("step failed");
    else state.counters["soft_evaluations"] = (*rec)->planner.sweeps;
  }
}
BENCHMARK(BM_MaxCausalEnt512_FirstIteration)->Unit(benchmark::kSecond)->Iterations(1);

// ---- ref_irl.py's problem: 128², slip 0.3, one-hot features, corner reward, γ = 0.99,
// 50 demonstrations of 256 states, θ ~ U[0, 1], soft VI to 1e-6, 256-step visitation ----
struct RefProblem {
  engine::TabularMdp mdp;
  std::vector<engine::Trajectory> demos;
  Eigen::VectorXd theta0;
};

const RefProblem& Ref128() {
  static const RefProblem p = [] {
    RefProblem r;
    gw::GridWorld g;
    g.width = g.height = 128;
    g.slip = 0.3;
    g.gamma = 0.99;
    r.mdp = gw::BuildMdp(g).value();
    const int S = r.mdp.num_states();
    r.mdp.state_features.resize(S, S);
    r.mdp.state_features.setIdentity();
    r.mdp.feature_names.assign(S, "cell");
    engine::Reward corner{Eigen::VectorXd::Unit(S, S - 1), {}};
    engine::ValueIterationOptions o;
    o.tolerance = 1e-6;
    const auto vi = engine::SolveValueIteration(r.mdp, corner, o);
    r.demos = engine::SampleTrajectories(r.mdp, vi.greedy, 50, 256, 0);
    engine::Rng rng(1);
    r.theta0.resize(S);
    for (int s = 0; s < S; ++s) r.theta0[s] = rng.Uniform();
    return r;
  }();
  return p;
}

ln::MaxEntOptions RefOptions() {
  ln::MaxEntOptions o;
  o.variant = ln::MaxEntVariant::kMaxCausalEnt;
  o.optimizer = ln::MaxEntOptimizer::kGradientAscent;
  o.learning_rate = 0.1;
  o.soft_vi_tolerance = 1e-6;
  o.visitation_horizon = 256;
  o.max_iterations = 1000;
  o.gradient_tolerance = 1e-12;
  o.initial_weights = Ref128().theta0;
  return o;
}

// the first iteration from θ_0 (cold: no warm start), like ref_irl.py --iters 1
void BM_MaxEntIteration128_Cold(benchmark::State& state) {
  const RefProblem& p = Ref128();
  for (auto _ : state) {
    state.PauseTiming();
    auto learner = ln::MaxEntLearner::Create(p.mdp, p.demos, RefOptions()).value();
    state.ResumeTiming();
    auto rec = learner->Step({});
    if (!rec.ok()) state.SkipWithError("step failed");
    else state.counters["soft_evaluations"] = (*rec)->planner.sweeps;
  }
}
BENCHMARK(BM_MaxEntIteration128_Cold)->Unit(benchmark::kMillisecond)->Iterations(3);

// a later iteration, warm-started from the previous one (the target configuration)
void BM_MaxEntIteration128_Warm(benchmark::State& state) {
  const RefProblem& p = Ref128();
  auto learner = ln::MaxEntLearner::Create(p.mdp, p.demos, RefOptions()).value();
  for (int i = 0; i < 3; ++i)
    if (!learner->Step({}).ok()) state.SkipWithError("step failed");
  for (auto _ : state)
    if (!learner->Step({}).ok()) state.SkipWithError("step failed");
  state.counters["soft_evaluations"] = learner->History().back()->planner.sweeps;
  state.counters["backward_s"] = learner->History().back()->planner.seconds;
}
BENCHMARK(BM_MaxEntIteration128_Warm)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_RefIrlPy_MaxEntIteration128(benchmark::State& state) {
  const char* env = std::getenv("APPRENTICE_REF_IRL");
  const std::string script = env ? env : APPRENTICE_SOURCE_DIR "/bench/ref_irl.py";
  const std::string cmd = "/usr/bin/python3 " + script +
                          " --algo maxent --n 128 --gamma 0.99 --iters 1 --trajs 50 --horizon 256 2>/dev/null";
  for (auto _ : state) {
    FILE* f = popen(cmd.c_str(), "r");
    if (!f) {
      state.SkipWithError("cannot run ref_irl.py");
      break;
    }
    std::string out;
    char buf[4096];
    while (size_t n = fread(buf, 1, sizeof buf, f)) out.append(buf, n);
    if (pclose(f) != 0 || out.find("t_iter_median") == std::string::npos) {
      state.SkipWithError("ref_irl.py failed (numpy/scipy for /usr/bin/python3?)");
      break;
    }
    const size_t at = out.find("\"t_iter_median\": ") + 17;
    state.SetIterationTime(std::strtod(out.c_str() + at, nullptr));
  }
}
BENCHMARK(BM_RefIrlPy_MaxEntIteration128)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
