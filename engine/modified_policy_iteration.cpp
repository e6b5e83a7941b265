// Policy iteration and modified policy iteration (Howard 1960; Puterman & Shin 1978; Puterman 2005
// §6.4–6.5) with value iteration's certificate (solvers.h).
//
// Loop: evaluate π_k (exactly by sparse LU, or approximately), back up Q = R + γPV, residual
// ‖max_a Q − V‖∞. Below the tolerance: return TV = max_a Q, whose distance to V* is at most
// γ·residual/(1−γ) because T is a γ-contraction (‖TV − V*‖ ≤ γ‖V − V*‖ ≤ γ‖TV − V‖/(1−γ)) — the
// bound value iteration reports for its last sweep, so both solvers stop on the same rule and
// break ties the same way. Otherwise π_{k+1}(s) = the lowest action within round-off of the best,
// switched only where it gains more than round-off.

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "engine/assert.h"
#include "engine/bellman_backup.h"
#include "engine/numeric.h"
#include "engine/solvers.h"

namespace apprentice::engine {
namespace {

// I − γP_π on a pattern fixed for the whole solve: the diagonal plus every successor of every
// state (zeros where π does not go), column-major for SparseLU. `slot` maps (s, j) to the value
// index of row s, column succ_j; `diagonal` maps s to (s, s).
class PolicySystemPattern {
 public:
  explicit PolicySystemPattern(const TabularMdp& mdp) : mdp_(mdp) {
    const int S = mdp.num_states();
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(static_cast<size_t>(S) * 8);
    for (StateId s = 0; s < S; ++s) {
      triplets.emplace_back(s, s, 1.0);
      if (!mdp.IsTerminal(s))
        for (StateId n : mdp.transitions.Successors(s)) triplets.emplace_back(s, n, 0.0);
    }
    matrix_.resize(S, S);
    matrix_.setFromTriplets(triplets.begin(), triplets.end());  // explicit zeros are kept
    matrix_.makeCompressed();
    auto index_of = [&](StateId row, StateId col) {
      const int* begin = matrix_.innerIndexPtr() + matrix_.outerIndexPtr()[col];
      const int* end = matrix_.innerIndexPtr() + matrix_.outerIndexPtr()[col + 1];
      const int* it = std::lower_bound(begin, end, row);
      APPRENTICE_ASSERT(it != end && *it == row);
      return static_cast<int>(it - matrix_.innerIndexPtr());
    };
    slot_begin_.resize(S + 1, 0);
    diagonal_.resize(S);
    for (StateId s = 0; s < S; ++s) {
      diagonal_[s] = index_of(s, s);
      slot_begin_[s + 1] = slot_begin_[s];
      if (mdp.IsTerminal(s)) continue;
      for (StateId n : mdp.transitions.Successors(s)) slot_.push_back(index_of(s, n));
      slot_begin_[s + 1] = static_cast<int>(slot_.size());
    }
  }

  // the values of I − γP_π for a deterministic π
  const Eigen::SparseMatrix<double>& Fill(const std::vector<ActionId>& pi) {
    double* values = matrix_.valuePtr();
    std::fill(values, values + matrix_.nonZeros(), 0.0);
    for (StateId s = 0; s < mdp_.num_states(); ++s) {
      values[diagonal_[s]] += 1.0;
      const int n = slot_begin_[s + 1] - slot_begin_[s];
      const double* p = mdp_.transitions.Block(s) + pi[s] * n;
      for (int j = 0; j < n; ++j) values[slot_[slot_begin_[s] + j]] -= mdp_.gamma * p[j];
    }
    return matrix_;
  }

 private:
  const TabularMdp& mdp_;
  Eigen::SparseMatrix<double> matrix_;
  std::vector<int> slot_, slot_begin_, diagonal_;
};

// Evaluates deterministic policies by the chosen method; keeps what can be reused between them.
class Evaluator {
 public:
  Evaluator(const TabularMdp& mdp, const Reward& r, const ModifiedPolicyIterationOptions& o)
      : mdp_(mdp), r_(r), o_(o) {
    if (o.evaluation != PolicyEvaluation::kSweeps) pattern_.emplace(mdp);
  }

  // V^π (or its approximation, from `v`) into v; false when the solve fails
  bool Evaluate(const std::vector<ActionId>& pi, Eigen::VectorXd& v) {
    const int S = mdp_.num_states(), A = mdp_.num_actions();
    Eigen::VectorXd rhs(S);
    for (StateId s = 0; s < S; ++s) rhs[s] = mdp_.IsTerminal(s) ? r_.state[s] : r_.At(s, pi[s], A);
    switch (o_.evaluation) {
      case PolicyEvaluation::kSparseLU: {
        const Eigen::SparseMatrix<double>& m = pattern_->Fill(pi);
        if (!analysed_) lu_.analyzePattern(m), analysed_ = true;
        lu_.factorize(m);
        if (lu_.info() != Eigen::Success) return false;
        v = lu_.solve(rhs);
        return lu_.info() == Eigen::Success;
      }
      case PolicyEvaluation::kIterative: {
        Eigen::BiCGSTAB<Eigen::SparseMatrix<double>> solver;
        solver.setTolerance(o_.evaluation_tolerance);
        solver.setMaxIterations(20'000);
        solver.compute(pattern_->Fill(pi));
        v = solver.solveWithGuess(rhs, v);
        // short of the tolerance (round-off) is still a usable evaluation: the stopping rule
        // certifies whatever values it gets
        return v.allFinite();
      }
      case PolicyEvaluation::kSweeps: {
        // Gauss–Seidel in place, states in decreasing order of their current value (value flows
        // from high to low along the policy, so one pass carries it far), alternating the
        // direction (symmetric Gauss–Seidel catches what runs against the order)
        order_.resize(S);
        for (StateId s = 0; s < S; ++s) order_[s] = s;
        std::stable_sort(order_.begin(), order_.end(), [&](StateId a, StateId b) { return v[a] > v[b]; });
        for (int k = 0; k < o_.evaluation_sweeps; ++k) {
          for (int i = 0; i < S; ++i) {
            const StateId s = order_[k % 2 ? S - 1 - i : i];
            if (mdp_.IsTerminal(s)) {
              v[s] = rhs[s];
              continue;
            }
            const auto succ = mdp_.transitions.Successors(s);
            const int n = static_cast<int>(succ.size());
            const double* p = mdp_.transitions.Block(s) + pi[s] * n;
            double acc = 0.0;
            for (int j = 0; j < n; ++j) acc += p[j] * v[succ[j]];
            v[s] = rhs[s] + mdp_.gamma * acc;
          }
        }
        return true;
      }
    }
    return false;
  }

 private:
  const TabularMdp& mdp_;
  const Reward& r_;
  const ModifiedPolicyIterationOptions& o_;
  std::optional<PolicySystemPattern> pattern_;
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu_;
  bool analysed_ = false;
  std::vector<StateId> order_;
};

}  // namespace

ModifiedPolicyIterationResult SolveModifiedPolicyIteration(const TabularMdp& mdp, const Reward& reward,
                                                           const ModifiedPolicyIterationOptions& options) {
  APPRENTICE_ASSERT(reward.state.size() == mdp.num_states());
  APPRENTICE_ASSERT(mdp.gamma < 1.0);
  const int S = mdp.num_states(), A = mdp.num_actions();
  ModifiedPolicyIterationResult out;
  Eigen::VectorXd v = options.initial_values.size() == S ? options.initial_values : Eigen::VectorXd::Zero(S);
  for (StateId s = 0; s < S; ++s)
    if (mdp.IsTerminal(s)) v[s] = reward.state[s];
  PolicyTable q(S, A);
  auto backup = [&] {  // q = R + γPV and the greedy values max_a Q
    Eigen::VectorXd tv(S);
    for (StateId s = 0; s < S; ++s) {
      if (mdp.IsTerminal(s)) {
        q.row(s).setConstant(reward.state[s]);
      } else {
        BackupStateQ(mdp, reward, v, s, q.row(s).data());
      }
      tv[s] = q.row(s).maxCoeff();
    }
    return tv;
  };
  std::vector<ActionId> pi = options.initial_policy;
  if (static_cast<int>(pi.size()) != S) {
    backup();
    pi.resize(S);
    for (StateId s = 0; s < S; ++s) pi[s] = TieBrokenArgmax(q.row(s), 0.0);
  }
  Evaluator evaluator(mdp, reward, options);
  out.residual = std::numeric_limits<double>::infinity();
  Eigen::VectorXd tv;
  for (;;) {
    if (options.stop.stop_requested()) {
      out.cancelled = true;
      break;
    }
    if (out.improvements >= options.max_improvements) break;
    if (!evaluator.Evaluate(pi, v)) break;  // a singular system: converged stays false
    ++out.improvements;
    tv = backup();
    double residual = 0.0;  // a NaN anywhere makes it NaN
    for (StateId s = 0; s < S; ++s) {
      const double d = std::abs(tv[s] - v[s]);
      residual = d != d || residual != residual ? std::numeric_limits<double>::quiet_NaN() : std::max(residual, d);
    }
    out.residual = residual;
    if (!(out.residual >= options.tolerance)) {  // also stops on NaN
      out.converged = std::isfinite(out.residual);
      break;
    }
    const double round_off = 1e-12 * (1.0 + v.cwiseAbs().maxCoeff());
    for (StateId s = 0; s < S; ++s)
      if (q(s, pi[s]) < tv[s] - round_off) pi[s] = TieBrokenArgmax(q.row(s), round_off);
  }
  out.sweeps = out.improvements;
  if (tv.size() == S && out.converged) v = tv;  // TV: the point the error bound is about
  out.values = v;
  out.error_bound = mdp.gamma * out.residual / (1.0 - mdp.gamma);
  backup();  // Q at the returned values, as value iteration's AllQ
  out.q = q;
  const double scale = S ? v.cwiseAbs().maxCoeff() : 0.0;
  const double tie = options.tie_tolerance >= 0.0 ? options.tie_tolerance
                                                  : 2.0 * out.error_bound + 1e-12 * (1.0 + scale);
  std::vector<ActionId> actions(S);
  for (StateId s = 0; s < S; ++s) actions[s] = TieBrokenArgmax(q.row(s), tie);
  out.greedy = Policy::Deterministic(std::move(actions), A);
  return out;
}

}  // namespace apprentice::engine
