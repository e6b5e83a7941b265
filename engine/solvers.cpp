#include "engine/solvers.h"

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/assert.h"
#include "engine/numeric.h"

namespace apprentice::engine {
namespace {

constexpr int kMaxInlineSuccessors = 64;

// Q(s, ·) = R(s, ·) + γ Σ_j P(succ_j | s, ·) v(succ_j) for a non-terminal state, written to q[0..A).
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
  const double rs = r.state[s];
  const double* rsa = r.state_action.size() ? r.state_action.data() + int64_t{s} * A : nullptr;
  for (int a = 0; a < A; ++a) {
    const double* p = block + a * n;
    double acc = 0.0;
    for (int j = 0; j < n; ++j) acc += p[j] * vs[j];
    q[a] = rs + (rsa ? rsa[a] : 0.0) + gamma * acc;
  }
}

struct HardMax {
  double operator()(const double* q, int n) const { return *std::max_element(q, q + n); }
};
struct SoftMax {
  double operator()(const double* q, int n) const { return LogSumExp(q, n); }
};

// residual ← max(residual, |change|), except that a NaN sticks (std::max would drop it)
inline void Track(double& residual, double change) {
  const double d = std::abs(change);
  if (d > residual || d != d) residual = d;
}

struct SweepStats {
  int sweeps = 0;
  double residual = std::numeric_limits<double>::infinity();
  bool converged = false;
  bool cancelled = false;
};

// Runs sweeps of V(s) ← combine_a Q(s, a) until the stopping rule in solvers.h holds.
template <typename Combine>
SweepStats Iterate(const TabularMdp& mdp, const Reward& r, const ValueIterationOptions& options,
                   Combine combine, Eigen::VectorXd& v) {
  const int S = mdp.num_states();
  const int A = mdp.num_actions();
  const Transitions& t = mdp.transitions;
  const double gamma = mdp.gamma;
  std::vector<double> q(A);
  SweepStats stats;
  Eigen::VectorXd next;
  if (options.order == SweepOrder::kJacobi) next.resize(S);

  while (stats.sweeps < options.max_sweeps) {
    if (options.stop.stop_requested()) {
      stats.cancelled = true;
      break;
    }
    double residual = 0.0;
    if (options.order == SweepOrder::kGaussSeidel) {
      const bool forward = stats.sweeps % 2 == 0;
      for (int i = 0; i < S; ++i) {
        const StateId s = forward ? i : S - 1 - i;
        if (mdp.IsTerminal(s)) continue;
        BackupQ(t, r, gamma, v.data(), s, q.data());
        const double value = combine(q.data(), A);
        Track(residual, value - v[s]);
        v[s] = value;
      }
    } else {
      for (StateId s = 0; s < S; ++s) {
        if (mdp.IsTerminal(s)) {
          next[s] = v[s];
          continue;
        }
        BackupQ(t, r, gamma, v.data(), s, q.data());
        next[s] = combine(q.data(), A);
        Track(residual, next[s] - v[s]);
      }
      v.swap(next);
    }
    ++stats.sweeps;
    stats.residual = residual;
    if (!(residual >= options.tolerance)) {  // also stops on NaN, reported by the caller
      stats.converged = std::isfinite(residual);
      break;
    }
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

}  // namespace

ValueIterationResult SolveValueIteration(const TabularMdp& mdp, const Reward& reward,
                                         const ValueIterationOptions& options) {
  CheckInputs(mdp, reward);
  APPRENTICE_ASSERT(mdp.gamma < 1.0);
  ValueIterationResult out;
  out.values = InitialValues(mdp, reward, options);
  const SweepStats stats = Iterate(mdp, reward, options, HardMax{}, out.values);
  out.sweeps = stats.sweeps;
  out.residual = stats.residual;
  out.converged = stats.converged;
  out.cancelled = stats.cancelled;
  out.error_bound = mdp.gamma * stats.residual / (1.0 - mdp.gamma);
  out.q = AllQ(mdp, reward, out.values);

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
  CheckInputs(mdp, reward);
  APPRENTICE_ASSERT(mdp.gamma < 1.0);
  SoftValueIterationResult out;
  out.values = InitialValues(mdp, reward, options);
  const SweepStats stats = Iterate(mdp, reward, options, SoftMax{}, out.values);
  out.sweeps = stats.sweeps;
  out.residual = stats.residual;
  out.converged = stats.converged;
  out.cancelled = stats.cancelled;
  out.error_bound = mdp.gamma * stats.residual / (1.0 - mdp.gamma);
  out.q = AllQ(mdp, reward, out.values);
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
                                       const Policy& policy) {
  CheckInputs(mdp, reward);
  const int S = mdp.num_states();
  const int A = mdp.num_actions();
  if (policy.num_states() != S || policy.num_actions() != A)
    return Error{"the policy does not match the MDP's states and actions"};
  const Transitions& t = mdp.transitions;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(t.NonZeros()) + S);
  Eigen::VectorXd b(S);
  for (StateId s = 0; s < S; ++s) {
    triplets.emplace_back(s, s, 1.0);
    if (mdp.IsTerminal(s)) {
      b[s] = reward.state[s];
      continue;
    }
    const auto succ = t.Successors(s);
    const int n = static_cast<int>(succ.size());
    const double* block = t.Block(s);
    double rhs = 0.0;
    for (int a = 0; a < A; ++a) {
      const double pa = policy.Probability(s, a);
      if (pa == 0.0) continue;
      rhs += pa * reward.At(s, a, A);
      for (int j = 0; j < n; ++j)
        if (block[a * n + j] != 0.0) triplets.emplace_back(s, succ[j], -mdp.gamma * pa * block[a * n + j]);
    }
    b[s] = rhs;
  }
  Eigen::SparseMatrix<double> m(S, S);
  m.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  lu.compute(m);
  if (lu.info() != Eigen::Success)
    return Error{"policy evaluation: I − γP_π is singular (γ = 1 with a cycle that never ends?)"};
  Eigen::VectorXd v = lu.solve(b);
  if (lu.info() != Eigen::Success || !v.allFinite())
    return Error{"policy evaluation: the linear solve failed"};
  return v;
}

double BellmanResidual(const TabularMdp& mdp, const Reward& reward, const Eigen::VectorXd& values) {
  const PolicyTable q = AllQ(mdp, reward, values);
  return (q.rowwise().maxCoeff() - values).cwiseAbs().maxCoeff();
}

}  // namespace apprentice::engine
