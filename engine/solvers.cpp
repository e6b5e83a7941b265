#include "engine/solvers.h"

#include <algorithm>
#include <cmath>
#include <barrier>
#include <limits>
#include <thread>
#include <unordered_map>

#include "engine/assert.h"
#include "engine/linear_solve.h"
#include "engine/numeric.h"

namespace apprentice::engine {
namespace {

constexpr int kMaxInlineSuccessors = 64;

// Q(s, ·) = R(s, ·) + γ Σ_j P(succ_j | s, ·) v(succ_j) for a non-terminal state, written to q[0..A),
// from the unpadded transitions (any shape; the sweeps below have faster kernels).
inline void BackupQ(const Transitions& t, const Reward& r, double gamma, const double* v, StateId s,
                    double* q) {
  const auto succ = t.Successors(s);
  const int n = static_cast<int>(succ.size());
  const int A = t.num_actions();
  const double* block = t.Block(s);
  double local[kMaxInlineSuccessors];
  std::vector<double> wide;
  double* vs = local;
  if (n > kMaxInlineSuccessors) {
    wide.resize(n);
    vs = wide.data();
  }
  for (int j = 0; j < n; ++j) vs[j] = v[succ[j]];
  for (int a = 0; a < A; ++a) {
    const double* p = block + a * n;
    double acc = 0.0;
    for (int j = 0; j < n; ++j) acc += p[j] * vs[j];
    q[a] = r.At(s, a, A) + gamma * acc;
  }
}

// max |change| over a sweep, where a NaN anywhere makes the result NaN (a bare std::max would
// drop it); branch-free, so it adds no dependency stall to the sweep
struct Residual {
  double max = 0.0;
  bool nan = false;
  void Add(double change) {
    const double d = std::abs(change);
    max = max < d ? d : max;
    nan |= d != d;
  }
  double Value() const { return nan ? std::numeric_limits<double>::quiet_NaN() : max; }
};

struct SweepStats {
  int sweeps = 0;
  double residual = std::numeric_limits<double>::infinity();
  bool converged = false;
  bool cancelled = false;
};

// A padded (ELLPACK) copy of the transitions used by the sweeps: every state has exactly `width`
// successor slots (missing ones repeat the state itself with probability 0), so the kernel is a
// branch-free loop whose trip counts are compile-time constants for the common shapes. Built once
// per solve in O(S·width); the shared probability blocks stay shared.
struct SweepLayout {
  int width = 0;  // 0: a state has more than kMaxPaddedWidth successors (use the generic path)
  std::vector<StateId> successors;  // S × width
  std::vector<int32_t> block;       // S: id of the state's probability block
  std::vector<double> blocks;       // width × A per block id (successor-major, so the backup
                                    // vectorises across actions)
  // When every block is "an intended successor, else random" — P(·|s, a) = keep·δ_{t(a)} + floor
  // with the same floor vector for every action (ε-random-action noise, as in the gridworlds;
  // keep = 1 − ε, Σ floor = ε) — a backup needs one dot product per state instead of one per
  // action: Q(s, a) = R(s, a) + γ (keep·V(succ_{t(a)}) + floor·V(succ)).
  bool noisy_targets = false;
  std::vector<double> floor;    // width per block id
  std::vector<double> keep;     // per block id
  std::vector<int32_t> target;  // A per block id: slot of the intended successor
  double uniform_keep = std::numeric_limits<double>::quiet_NaN();  // keep, when every block shares it
};
constexpr int kMaxPaddedWidth = 6;

// Writes the noisy-target form of one padded block (width × A, successor-major) if it has one.
bool NoisyTargetForm(const double* block, int width, int A, double* floor, double* keep,
                     int32_t* target) {
  constexpr double kTolerance = 1e-15;
  double noise = 0.0;
  for (int j = 0; j < width; ++j) {
    double m = block[j * A];
    for (int a = 1; a < A; ++a) m = std::min(m, block[j * A + a]);
    floor[j] = m;
    noise += m;
  }
  *keep = 1.0 - noise;
  for (int a = 0; a < A; ++a) {
    target[a] = -1;
    for (int j = 0; j < width; ++j) {
      const double extra = block[j * A + a] - floor[j];
      if (extra <= kTolerance) continue;
      if (target[a] >= 0 || std::abs(extra - *keep) > kTolerance) return false;
      target[a] = j;
    }
    if (target[a] < 0) {
      if (*keep > kTolerance) return false;
      target[a] = 0;  // pure noise: keep = 0, any slot
    }
  }
  return true;
}

SweepLayout MakeSweepLayout(const Transitions& t) {
  SweepLayout l;
  const int S = t.num_states();
  const int A = t.num_actions();
  int width = 1;
  for (StateId s = 0; s < S; ++s) width = std::max(width, static_cast<int>(t.Successors(s).size()));
  if (width > kMaxPaddedWidth) return l;
  l.width = width;
  l.successors.resize(static_cast<size_t>(S) * width);
  l.block.resize(S);
  std::unordered_map<const double*, int32_t> remap;  // original block → block id
  for (StateId s = 0; s < S; ++s) {
    const auto succ = t.Successors(s);
    const int n = static_cast<int>(succ.size());
    for (int j = 0; j < width; ++j) l.successors[static_cast<size_t>(s) * width + j] = j < n ? succ[j] : s;
    auto [it, inserted] = remap.try_emplace(t.Block(s), static_cast<int32_t>(remap.size()));
    if (inserted) {
      for (int j = 0; j < width; ++j)
        for (int a = 0; a < A; ++a) l.blocks.push_back(j < n ? t.Block(s)[a * n + j] : 0.0);
    }
    l.block[s] = it->second;
  }
  const int num_blocks = static_cast<int>(remap.size());
  l.floor.resize(static_cast<size_t>(num_blocks) * width);
  l.keep.resize(num_blocks);
  l.target.resize(static_cast<size_t>(num_blocks) * A);
  l.noisy_targets = true;
  for (int b = 0; b < num_blocks && l.noisy_targets; ++b)
    l.noisy_targets = NoisyTargetForm(l.blocks.data() + static_cast<size_t>(b) * width * A, width, A,
                                      l.floor.data() + static_cast<size_t>(b) * width, &l.keep[b],
                                      l.target.data() + static_cast<size_t>(b) * A);
  if (l.noisy_targets && std::all_of(l.keep.begin(), l.keep.end(), [&](double k) { return k == l.keep[0]; }))
    l.uniform_keep = l.keep[0];
  return l;
}

// What one sweep over a range of states reads and writes. v_out may alias v_in (Gauss–Seidel).
struct SweepContext {
  const SweepLayout* layout;
  const Transitions* transitions;
  const Reward* reward;
  const double* state_reward;
  const double* state_action_reward;  // null when the reward has none
  const uint8_t* terminal;            // null when the MDP has none
  double gamma;
  const double* v_in;
  double* v_out;
  // Soft sweeps with noisy targets, one keep and no state-action reward: log Σ_a exp Q(s, a)
  // = R(s) + γ·noise(s) + shift + log Σ_a E(t_a) with E(s') = exp(γ·keep·V(s') − shift), so a
  // sweep takes S exps (one per state, in a prepare pass) instead of S·A.
  bool exp_ready = false;
  double exp_shift = 0.0;
  double* exp_values = nullptr;  // S
};

// the prepare pass of the soft sweep above, over a range of states
void PrepareSoftExp(const SweepContext& c, StateId begin, StateId end) {
  const double scale = c.gamma * c.layout->uniform_keep;
  for (StateId s = begin; s < end; ++s) c.exp_values[s] = std::exp(scale * c.v_in[s] - c.exp_shift);
}

template <int kA>
inline double CombineMax(const double* q) {
  double m = q[0];
  for (int a = 1; a < kA; ++a) m = q[a] > m ? q[a] : m;
  return m;
}

template <int kA>
inline double CombineSoft(const double* q) {
  const double m = CombineMax<kA>(q);
  if (!std::isfinite(m)) return m;
  double sum = 0.0;
  for (int a = 0; a < kA; ++a) sum += std::exp(q[a] - m);
  return m + std::log(sum);
}

// Soft sweeps spend their time in exp and log, so they work in chunks: Q of kChunk states into
// one array, then Eigen's vectorised exp and log over the whole chunk.
constexpr int kSoftChunk = 256;

template <int kA, typename QFn>
double SoftSweepChunked(const SweepContext& c, StateId begin, StateId end, QFn&& q_of) {
  alignas(64) double q[kSoftChunk * kA];
  alignas(64) double m[kSoftChunk];
  Residual residual;
  for (StateId chunk = begin; chunk < end; chunk += kSoftChunk) {
    const int n = std::min<StateId>(kSoftChunk, end - chunk);
    for (int i = 0; i < n; ++i) {
      double* qs = q + i * kA;
      q_of(chunk + i, qs);
      m[i] = CombineMax<kA>(qs);
      const double shift = std::isfinite(m[i]) ? m[i] : 0.0;
      for (int a = 0; a < kA; ++a) qs[a] -= shift;
    }
    Eigen::Map<Eigen::ArrayXd> all(q, int64_t{n} * kA);
    all = all.exp();
    for (int i = 0; i < n; ++i) {
      double sum = 0.0;
      for (int a = 0; a < kA; ++a) sum += q[i * kA + a];
      m[i] = std::isfinite(m[i]) ? m[i] + std::log(sum) : m[i];
    }
    for (int i = 0; i < n; ++i) {
      const StateId s = chunk + i;
      const double value = c.terminal && c.terminal[s] ? c.v_in[s] : m[i];
      residual.Add(value - c.v_in[s]);
      c.v_out[s] = value;
    }
  }
  return residual.Value();
}

// the fixed-shape kernel: kA actions, kW successor slots per state
template <int kA, int kW, bool kSoft>
double SweepFixed(const SweepContext& c, StateId begin, StateId end) {
  const StateId* succ_all = c.layout->successors.data();
  const int32_t* block_of = c.layout->block.data();
  const double* blocks = c.layout->blocks.data();
  Residual residual;
  for (StateId s = begin; s < end; ++s) {
    if (c.terminal && c.terminal[s]) {
      c.v_out[s] = c.v_in[s];
      continue;
    }
    const StateId* succ = succ_all + static_cast<size_t>(s) * kW;
    const double* p = blocks + static_cast<size_t>(block_of[s]) * (kW * kA);
    Eigen::Matrix<double, kW, 1> vs;
    for (int j = 0; j < kW; ++j) vs[j] = c.v_in[succ[j]];
    const double rs = c.state_reward[s];
    const double* rsa = c.state_action_reward ? c.state_action_reward + static_cast<size_t>(s) * kA : nullptr;
    // kA × kW probabilities (column j: successor j under every action) times the kW values
    Eigen::Matrix<double, kA, 1> acc =
        (Eigen::Map<const Eigen::Matrix<double, kA, kW>>(p) * vs).eval();
    double q[kA];
    for (int a = 0; a < kA; ++a) q[a] = rs + (rsa ? rsa[a] : 0.0) + c.gamma * acc[a];
    const double value = kSoft ? CombineSoft<kA>(q) : CombineMax<kA>(q);
    residual.Add(value - c.v_in[s]);
    c.v_out[s] = value;
  }
  return residual.Value();
}

// the noisy-target kernel (see SweepLayout): one dot product per state
template <int kA, int kW, bool kSoft>
inline double NoisyBackup(const SweepContext& c, StateId s) {
  const SweepLayout& l = *c.layout;
  const StateId* succ = l.successors.data() + static_cast<size_t>(s) * kW;
  const int32_t b = l.block[s];
  const double* floor = l.floor.data() + static_cast<size_t>(b) * kW;
  const int32_t* target = l.target.data() + static_cast<size_t>(b) * kA;
  double vs[kW];
  for (int j = 0; j < kW; ++j) vs[j] = c.v_in[succ[j]];
  // two interleaved partial sums: half the dependency chain of one running sum
  double acc0 = 0.0, acc1 = 0.0;
  for (int j = 0; j + 1 < kW; j += 2) {
    acc0 += floor[j] * vs[j];
    acc1 += floor[j + 1] * vs[j + 1];
  }
  if (kW % 2) acc0 += floor[kW - 1] * vs[kW - 1];
  const double noise = acc0 + acc1;
  const double keep = l.keep[b];
  const double rs = c.state_reward[s];
  if (!kSoft && !c.state_action_reward) {
    // max_a Q(s, a) = R(s) + γ (keep · max_a V(succ_{t(a)}) + noise)
    double best = vs[target[0]];
    for (int a = 1; a < kA; ++a) best = std::max(best, vs[target[a]]);
    return rs + c.gamma * (keep * best + noise);
  }
  const double* rsa = c.state_action_reward ? c.state_action_reward + static_cast<size_t>(s) * kA : nullptr;
  double q[kA];
  for (int a = 0; a < kA; ++a) q[a] = rs + (rsa ? rsa[a] : 0.0) + c.gamma * (keep * vs[target[a]] + noise);
  return kSoft ? CombineSoft<kA>(q) : CombineMax<kA>(q);
}

template <int kA, int kW, bool kSoft>
double SweepNoisy(const SweepContext& c, StateId begin, StateId end) {
  if constexpr (kSoft) {
    const SweepLayout& l = *c.layout;
    if (c.exp_ready) {
      Residual residual;
      for (StateId s = begin; s < end; ++s) {
        if (c.terminal && c.terminal[s]) {
          c.v_out[s] = c.v_in[s];
          continue;
        }
        const StateId* succ = l.successors.data() + static_cast<size_t>(s) * kW;
        const int32_t b = l.block[s];
        const double* floor = l.floor.data() + static_cast<size_t>(b) * kW;
        const int32_t* target = l.target.data() + static_cast<size_t>(b) * kA;
        double noise = 0.0, sum = 0.0;
        for (int j = 0; j < kW; ++j) noise += floor[j] * c.v_in[succ[j]];
        for (int a = 0; a < kA; ++a) sum += c.exp_values[succ[target[a]]];
        const double value = c.state_reward[s] + c.gamma * noise + c.exp_shift + std::log(sum);
        residual.Add(value - c.v_in[s]);
        c.v_out[s] = value;
      }
      return residual.Value();
    }
    return SoftSweepChunked<kA>(c, begin, end, [&](StateId s, double* q) {
      const StateId* succ = l.successors.data() + static_cast<size_t>(s) * kW;
      const int32_t b = l.block[s];
      const double* floor = l.floor.data() + static_cast<size_t>(b) * kW;
      const int32_t* target = l.target.data() + static_cast<size_t>(b) * kA;
      double vs[kW];
      double noise = 0.0;
      for (int j = 0; j < kW; ++j) noise += floor[j] * (vs[j] = c.v_in[succ[j]]);
      const double* rsa = c.state_action_reward ? c.state_action_reward + static_cast<size_t>(s) * kA : nullptr;
      for (int a = 0; a < kA; ++a)
        q[a] = c.state_reward[s] + (rsa ? rsa[a] : 0.0) + c.gamma * (l.keep[b] * vs[target[a]] + noise);
    });
  }
  Residual residual;
  for (StateId s = begin; s < end; ++s) {
    if (c.terminal && c.terminal[s]) {
      c.v_out[s] = c.v_in[s];
      continue;
    }
    const double value = NoisyBackup<kA, kW, kSoft>(c, s);
    residual.Add(value - c.v_in[s]);
    c.v_out[s] = value;
  }
  return residual.Value();
}

// any shape, through the unpadded transitions
template <bool kSoft>
double SweepGeneric(const SweepContext& c, StateId begin, StateId end) {
  const int A = c.transitions->num_actions();
  std::vector<double> q(A);
  Residual residual;
  for (StateId s = begin; s < end; ++s) {
    if (c.terminal && c.terminal[s]) {
      c.v_out[s] = c.v_in[s];
      continue;
    }
    BackupQ(*c.transitions, *c.reward, c.gamma, c.v_in, s, q.data());
    const double value = kSoft ? LogSumExp(q.data(), A) : *std::max_element(q.begin(), q.end());
    residual.Add(value - c.v_in[s]);
    c.v_out[s] = value;
  }
  return residual.Value();
}

using SweepFn = double (*)(const SweepContext&, StateId, StateId);

template <int kA, bool kSoft, bool kNoisy>
SweepFn PickWidth(int width) {
  switch (width) {
#define APPRENTICE_WIDTH(W) \
  case W: return kNoisy ? &SweepNoisy<kA, W, kSoft> : &SweepFixed<kA, W, kSoft>;
    APPRENTICE_WIDTH(1) APPRENTICE_WIDTH(2) APPRENTICE_WIDTH(3)
    APPRENTICE_WIDTH(4) APPRENTICE_WIDTH(5) APPRENTICE_WIDTH(6)
#undef APPRENTICE_WIDTH
    default: return &SweepGeneric<kSoft>;
  }
}

template <bool kSoft>
SweepFn PickSweep(const SweepLayout& layout, int num_actions) {
  if (layout.width == 0) return &SweepGeneric<kSoft>;
  const bool noisy = layout.noisy_targets;
  switch (num_actions) {
    case 2: return noisy ? PickWidth<2, kSoft, true>(layout.width) : PickWidth<2, kSoft, false>(layout.width);
    case 3: return noisy ? PickWidth<3, kSoft, true>(layout.width) : PickWidth<3, kSoft, false>(layout.width);
    case 4: return noisy ? PickWidth<4, kSoft, true>(layout.width) : PickWidth<4, kSoft, false>(layout.width);
    case 5: return noisy ? PickWidth<5, kSoft, true>(layout.width) : PickWidth<5, kSoft, false>(layout.width);
    default: return &SweepGeneric<kSoft>;
  }
}

// Runs sweeps of V(s) ← combine_a Q(s, a) until the stopping rule in solvers.h holds. Jacobi
// sweeps split the states over `threads` workers (the values are the same for any thread count:
// every state is computed from the previous sweep alone).
template <bool kSoft>
SweepStats Iterate(const TabularMdp& mdp, const Reward& r, const ValueIterationOptions& options,
                   Eigen::VectorXd& v) {
  const int S = mdp.num_states();
  const SweepLayout layout = MakeSweepLayout(mdp.transitions);
  const SweepFn sweep = PickSweep<kSoft>(layout, mdp.num_actions());
  SweepContext context{&layout,
                       &mdp.transitions,
                       &r,
                       r.state.data(),
                       r.state_action.size() ? r.state_action.data() : nullptr,
                       mdp.terminal.empty() ? nullptr : mdp.terminal.data(),
                       mdp.gamma,
                       v.data(),
                       v.data()};
  const bool shared_exp = kSoft && std::isfinite(layout.uniform_keep) && !context.state_action_reward;
  std::vector<double> exp_values(shared_exp ? S : 0);
  context.exp_values = exp_values.data();
  SweepStats stats;
  const bool jacobi = options.order == SweepOrder::kJacobi;
  Eigen::VectorXd next;
  if (jacobi) next.resize(S);
  int threads = options.threads > 0 ? options.threads
                                    : (S >= 8192 ? static_cast<int>(std::thread::hardware_concurrency()) : 1);
  threads = jacobi ? std::clamp(threads, 1, std::max(1, S / 1024)) : 1;

  // workers 1..threads−1 each own a slice; the calling thread takes slice 0
  std::vector<double> partial(threads, 0.0);
  std::barrier sync(threads);
  bool finished = false;
  auto slice = [&](int w, StateId& b, StateId& e) {
    b = static_cast<StateId>(int64_t{S} * w / threads);
    e = static_cast<StateId>(int64_t{S} * (w + 1) / threads);
  };
  std::vector<std::jthread> workers;
  for (int w = 1; w < threads; ++w)
    workers.emplace_back([&, w] {
      StateId b, e;
      slice(w, b, e);
      for (;;) {
        sync.arrive_and_wait();  // sweep starts (or the solve ends)
        if (finished) return;
        if (context.exp_ready) {
          PrepareSoftExp(context, b, e);
          sync.arrive_and_wait();  // every E(s') is ready
        }
        partial[w] = sweep(context, b, e);
        sync.arrive_and_wait();  // sweep done
      }
    });

  while (stats.sweeps < options.max_sweeps) {
    if (options.stop.stop_requested()) {
      stats.cancelled = true;
      break;
    }
    context.v_in = v.data();
    context.v_out = jacobi ? next.data() : v.data();
    // the shared exps need γ·keep·V to span less than ~600 (no underflow to 0 in any sum)
    context.exp_ready = false;
    if (shared_exp && jacobi) {
      const double hi = v.maxCoeff() * mdp.gamma * layout.uniform_keep;
      const double lo = v.minCoeff() * mdp.gamma * layout.uniform_keep;
      context.exp_shift = hi;
      context.exp_ready = std::isfinite(hi) && std::isfinite(lo) && hi - lo < 600.0;
    }
    double residual;
    if (threads > 1) {
      sync.arrive_and_wait();
      StateId b, e;
      slice(0, b, e);
      if (context.exp_ready) {
        PrepareSoftExp(context, b, e);
        sync.arrive_and_wait();
      }
      partial[0] = sweep(context, b, e);
      sync.arrive_and_wait();
      Residual all;
      for (double p : partial) all.Add(p);
      residual = all.Value();
    } else {
      if (context.exp_ready) PrepareSoftExp(context, 0, S);
      residual = sweep(context, 0, S);
    }
    if (jacobi) v.swap(next);
    ++stats.sweeps;
    stats.residual = residual;
    if (!(residual >= options.tolerance)) {  // also stops on NaN, reported by the caller
      stats.converged = std::isfinite(residual);
      break;
    }
  }
  if (threads > 1) {
    finished = true;
    sync.arrive_and_wait();
  }
  return stats;
}

Eigen::VectorXd InitialValues(const TabularMdp& mdp, const Reward& r,
                              const ValueIterationOptions& options) {
  Eigen::VectorXd v = options.initial_values.size() == mdp.num_states()
                          ? options.initial_values
                          : Eigen::VectorXd::Zero(mdp.num_states());
  for (StateId s = 0; s < mdp.num_states(); ++s)
    if (mdp.IsTerminal(s)) v[s] = r.state[s];
  return v;
}

PolicyTable AllQ(const TabularMdp& mdp, const Reward& r, const Eigen::VectorXd& v) {
  const int S = mdp.num_states();
  const int A = mdp.num_actions();
  PolicyTable q(S, A);
  for (StateId s = 0; s < S; ++s) {
    if (mdp.IsTerminal(s)) {
      q.row(s).setConstant(r.state[s]);
    } else {
      BackupQ(mdp.transitions, r, mdp.gamma, v.data(), s, q.row(s).data());
    }
  }
  return q;
}

void CheckInputs(const TabularMdp& mdp, const Reward& r) {
  APPRENTICE_ASSERT(r.state.size() == mdp.num_states());
  APPRENTICE_ASSERT(r.state_action.size() == 0 ||
                    r.state_action.size() == int64_t{mdp.num_states()} * mdp.num_actions());
}

// Sweeps to the stopping rule and fills everything IterativeSolve holds.
template <bool kSoft>
void Solve(const TabularMdp& mdp, const Reward& reward, const ValueIterationOptions& options,
           IterativeSolve& out) {
  CheckInputs(mdp, reward);
  APPRENTICE_ASSERT(mdp.gamma < 1.0);
  out.values = InitialValues(mdp, reward, options);
  const SweepStats stats = Iterate<kSoft>(mdp, reward, options, out.values);
  out.sweeps = stats.sweeps;
  out.residual = stats.residual;
  out.converged = stats.converged;
  out.cancelled = stats.cancelled;
  out.error_bound = mdp.gamma * stats.residual / (1.0 - mdp.gamma);
  out.q = AllQ(mdp, reward, out.values);
}

}  // namespace

ValueIterationResult SolveValueIteration(const TabularMdp& mdp, const Reward& reward,
                                         const ValueIterationOptions& options) {
  ValueIterationResult out;
  Solve<false>(mdp, reward, options, out);
  const double scale = out.values.size() ? out.values.cwiseAbs().maxCoeff() : 0.0;
  const double tie = options.tie_tolerance >= 0.0
                         ? options.tie_tolerance
                         : 2.0 * out.error_bound + 1e-12 * (1.0 + scale);
  std::vector<ActionId> actions(mdp.num_states());
  for (StateId s = 0; s < mdp.num_states(); ++s) actions[s] = TieBrokenArgmax(out.q.row(s), tie);
  out.greedy = Policy::Deterministic(std::move(actions), mdp.num_actions());
  return out;
}

SoftValueIterationResult SolveSoftValueIteration(const TabularMdp& mdp, const Reward& reward,
                                                 const ValueIterationOptions& options) {
  SoftValueIterationResult out;
  Solve<true>(mdp, reward, options, out);
  out.policy = Policy::Stochastic(SoftmaxRows(out.q));
  return out;
}

FiniteHorizonResult SolveFiniteHorizon(const TabularMdp& mdp, const Reward& reward, int horizon,
                                       Backup backup, double discount) {
  CheckInputs(mdp, reward);
  APPRENTICE_ASSERT(horizon >= 0);
  const int S = mdp.num_states();
  const int A = mdp.num_actions();
  const Transitions& t = mdp.transitions;
  FiniteHorizonResult out;
  out.values.assign(horizon + 1, Eigen::VectorXd::Zero(S));
  out.policy.steps.resize(horizon);
  for (StateId s = 0; s < S; ++s)
    if (mdp.IsTerminal(s)) out.values[horizon][s] = reward.state[s];

  PolicyTable q(S, A);
  std::vector<double> shifted;
  for (int step = horizon - 1; step >= 0; --step) {
    const Eigen::VectorXd& next = out.values[step + 1];
    Eigen::VectorXd& v = out.values[step];
    for (StateId s = 0; s < S; ++s) {
      double* qs = q.row(s).data();
      if (mdp.IsTerminal(s)) {
        std::fill(qs, qs + A, reward.state[s]);
        v[s] = reward.state[s];
        continue;
      }
      if (backup == Backup::kSoftOptimistic) {
        // log Σ_j P_j exp(discount·V(s'_j)), max-shifted over the successors
        const auto succ = t.Successors(s);
        const int n = static_cast<int>(succ.size());
        const double* block = t.Block(s);
        shifted.resize(n);
        double m = -std::numeric_limits<double>::infinity();
        for (int j = 0; j < n; ++j) m = std::max(m, discount * next[succ[j]]);
        for (int a = 0; a < A; ++a) {
          double acc = 0.0;
          if (std::isfinite(m))
            for (int j = 0; j < n; ++j) acc += block[a * n + j] * std::exp(discount * next[succ[j]] - m);
          qs[a] = reward.At(s, a, A) + (acc > 0.0 ? m + std::log(acc)
                                                 : -std::numeric_limits<double>::infinity());
        }
      } else {
        BackupQ(t, reward, discount, next.data(), s, qs);
      }
      v[s] = backup == Backup::kMax ? *std::max_element(qs, qs + A) : LogSumExp(qs, A);
    }
    if (backup == Backup::kMax) {
      std::vector<ActionId> actions(S);
      for (StateId s = 0; s < S; ++s) actions[s] = TieBrokenArgmax(q.row(s), 1e-12);
      out.policy.steps[step] = Policy::Deterministic(std::move(actions), A);
    } else {
      out.policy.steps[step] = Policy::Stochastic(SoftmaxRows(q));
    }
  }
  return out;
}

Result<Eigen::VectorXd> EvaluatePolicy(const TabularMdp& mdp, const Reward& reward,
                                       const Policy& policy, const Eigen::VectorXd& guess) {
  CheckInputs(mdp, reward);
  const int S = mdp.num_states();
  const int A = mdp.num_actions();
  if (policy.num_states() != S || policy.num_actions() != A)
    return Error{"the policy does not match the MDP's states and actions"};
  Eigen::VectorXd b(S);
  for (StateId s = 0; s < S; ++s) {
    if (mdp.IsTerminal(s)) {
      b[s] = reward.state[s];
      continue;
    }
    double rhs = 0.0;
    for (int a = 0; a < A; ++a)
      if (const double pa = policy.Probability(s, a); pa != 0.0) rhs += pa * reward.At(s, a, A);
    b[s] = rhs;
  }
  // (I − γP_π) V = b to round-off (a relative residual of 1e-14, or the floor of computing it) by
  // BiCGSTAB–SGS, sparse LU where that fails: with LU's fill-in one evaluation of a 1024² grid
  // took 18 s, against 4 s (docs/solvers.md, "Exact solves of large worlds")
  Result<Eigen::VectorXd> v = SolveSparse(PolicySystem(mdp, policy), b, guess, 1e-14);
  if (!v) return Error{"policy evaluation: I − γP_π is singular (γ = 1 with a cycle that never ends?)"};
  return v;
}

double BellmanResidual(const TabularMdp& mdp, const Reward& reward, const Eigen::VectorXd& values) {
  const PolicyTable q = AllQ(mdp, reward, values);
  return (q.rowwise().maxCoeff() - values).cwiseAbs().maxCoeff();
}

}  // namespace apprentice::engine
