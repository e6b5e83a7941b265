#include "engine/linear_solve.h"

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace apprentice::engine {
namespace {

// BiCGSTAB (van der Vorst 1992) on m x = b with the symmetric Gauss–Seidel preconditioner
// M = (D + L) D⁻¹ (D + U) of m = D + L + U (Saad 2003, §10.2), split between the two sides and
// applied by Eisenstat's trick (S. C. Eisenstat, "Efficient implementation of a class of
// preconditioned conjugate gradient methods", SIAM J. Sci. Stat. Comput. 2, 1981; PETSc's
// PCEISENSTAT is the same idea). Policy systems suit SGS:
// much of P_π's mass lies on one side of the diagonal in the states' order (the highway's cars
// only move back, so a successor mostly has a smaller index), and each sweep carries value along
// all of it at once, where the diagonal (Jacobi) preconditioner moves it one transition per
// iteration.
//
// Why by hand: Eigen's BiCGSTAB applies a preconditioner from the right, so every iteration costs
// two products with m and two SGS solves, four passes over the matrix. Row-scaled to a unit
// diagonal, m' = D⁻¹m = I + L' + U', the split operator Â = (I + L')⁻¹ m' (I + U')⁻¹ has the
// spectrum of M⁻¹m and, with t = (I + U')⁻¹ x,
//     Â x = t + (I + L')⁻¹ (x − t),
// one backward and one forward substitution: a single pass. BiCGSTAB then solves Â y = b̂ with
// b̂ = (I + L')⁻¹ D⁻¹ b, and x = (I + U')⁻¹ y. It stops on the true residual ‖b − m x‖ ≤ tol ‖b‖,
// recomputed at the end (the recursive one only says when to look).
class SplitSgsBicgstab {
 public:
  explicit SplitSgsBicgstab(const Eigen::SparseMatrix<double, Eigen::RowMajor>& m)
      : n_(static_cast<int>(m.rows())),
        outer_(m.outerIndexPtr()),
        inner_(m.innerIndexPtr()),
        value_(m.valuePtr()),
        diagonal_at_(static_cast<size_t>(n_)),
        inverse_diagonal_(n_) {
    for (int i = 0; i < n_; ++i) {  // rows are sorted: L, then the diagonal, then U
      const int* begin = inner_ + outer_[i];
      const int* end = inner_ + outer_[i + 1];
      const int* at = std::lower_bound(begin, end, i);
      diagonal_at_[static_cast<size_t>(i)] = static_cast<int>(at - inner_);
      const double d = at != end && *at == i ? value_[at - inner_] : 0.0;
      usable_ = usable_ && d != 0.0 && std::isfinite(d);
      inverse_diagonal_[i] = d != 0.0 ? 1.0 / d : 0.0;
    }
  }

  /// false when a diagonal entry is zero (the splitting needs D invertible)
  bool usable() const { return usable_; }

  /// x with ‖b − m x‖ ≤ tolerance ‖b‖, or nothing within `max_iterations`
  std::optional<Eigen::VectorXd> Solve(const Eigen::VectorXd& b, const Eigen::VectorXd& guess,
                                       double tolerance, int max_iterations, int& iterations) const {
    const double b_norm = b.norm();
    Eigen::VectorXd x = guess.size() == n_ ? guess : Eigen::VectorXd::Zero(n_);
    if (b_norm == 0.0) return Eigen::VectorXd::Zero(n_);
    const double target = tolerance * b_norm;
    double floor = 0.0;
    Eigen::VectorXd r = Residual(b, x, floor);  // b − m x
    if (r.norm() <= target) return x;
    // the recursive residual lives in Â's space: stop it at the target scaled by ‖r̂‖/‖r‖, then
    // look at the true residual and go on, tighter by what the look missed by
    double safety = 1.0;
    double previous_norm = std::numeric_limits<double>::infinity();
    iterations = 0;
    while (iterations < max_iterations) {
      // y = (I + U') x; r̂ = (I + L')⁻¹ D⁻¹ r
      Eigen::VectorXd y = x;
      AddStrictUpper(x, y);
      const double r_norm = r.norm();
      for (int i = 0; i < n_; ++i) r[i] *= inverse_diagonal_[i];
      ForwardInPlace(r);
      const int done = Iterate(y, r, safety * target * r.norm() / r_norm, max_iterations - iterations);
      if (done == 0) return std::nullopt;  // a breakdown: the caller falls back to a direct solve
      iterations += done;
      x = std::move(y);
      BackwardInPlace(x);
      r = Residual(b, x, floor);
      const double true_norm = r.norm();
      if (!std::isfinite(true_norm)) return std::nullopt;
      // met, or stalled where double precision cannot show a smaller one: within the round-off
      // floor and less than halved by a whole round (a tolerance below that floor, such as 1e-13
      // on an occupancy whose ‖D‖ is small, asks for more than the arithmetic can give)
      const bool at_round_off = true_norm <= 2.0 * floor && true_norm > 0.5 * previous_norm;
      if (true_norm <= target || at_round_off) return x;
      previous_norm = true_norm;
      safety *= std::clamp(target / true_norm, 1e-3, 0.5);
    }
    return std::nullopt;
  }

 private:
  // b − m x, and in `floor` the round-off of computing it in double precision: component i is
  // uncertain by about (nnz_i + 1)·ε·(|b_i| + Σ_k |m_ik x_k|) (the bound |fl(m x) − m x| ≤
  // γ_n |m| |x| of Higham, "Accuracy and Stability of Numerical Algorithms", 2002, ch. 3), so a
  // residual below ‖floor‖ is as small as this arithmetic can show
  Eigen::VectorXd Residual(const Eigen::VectorXd& b, const Eigen::VectorXd& x, double& floor) const {
    Eigen::VectorXd r(n_);
    double floor2 = 0.0;
    for (int i = 0; i < n_; ++i) {
      double acc = b[i];
      double magnitude = std::abs(b[i]);
      for (int k = outer_[i]; k < outer_[i + 1]; ++k) {
        const double term = value_[k] * x[inner_[k]];
        acc -= term;
        magnitude += std::abs(term);
      }
      r[i] = acc;
      const double f = (outer_[i + 1] - outer_[i] + 1) * std::numeric_limits<double>::epsilon() * magnitude;
      floor2 += f * f;
    }
    floor = std::sqrt(floor2);
    return r;
  }
  // y += U' x (U' = D⁻¹ U, the strict upper part row-scaled)
  void AddStrictUpper(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
    for (int i = 0; i < n_; ++i) {
      double acc = 0.0;
      for (int k = diagonal_at_[static_cast<size_t>(i)] + 1; k < outer_[i + 1]; ++k) acc += value_[k] * x[inner_[k]];
      y[i] += acc * inverse_diagonal_[i];
    }
  }
  // v ← (I + L')⁻¹ v
  void ForwardInPlace(Eigen::VectorXd& v) const {
    for (int i = 0; i < n_; ++i) {
      double acc = 0.0;
      for (int k = outer_[i]; k < diagonal_at_[static_cast<size_t>(i)]; ++k) acc += value_[k] * v[inner_[k]];
      v[i] -= acc * inverse_diagonal_[i];
    }
  }
  // v ← (I + U')⁻¹ v
  void BackwardInPlace(Eigen::VectorXd& v) const {
    for (int i = n_ - 1; i >= 0; --i) {
      double acc = 0.0;
      for (int k = diagonal_at_[static_cast<size_t>(i)] + 1; k < outer_[i + 1]; ++k) acc += value_[k] * v[inner_[k]];
      v[i] -= acc * inverse_diagonal_[i];
    }
  }
  // out = Â x = t + (I + L')⁻¹ (x − t), t = (I + U')⁻¹ x; `t` is scratch
  void Apply(const Eigen::VectorXd& x, Eigen::VectorXd& out, Eigen::VectorXd& t) const {
    t = x;
    BackwardInPlace(t);
    out = x - t;
    ForwardInPlace(out);
    out += t;
  }
  // BiCGSTAB on Â y = b̂ from y with residual r = b̂ − Â y, until ‖r‖ ≤ target; the iterations
  // done, 0 after a breakdown before the first
  int Iterate(Eigen::VectorXd& y, Eigen::VectorXd& r, double target, int budget) const {
    Eigen::VectorXd r0 = r, p = Eigen::VectorXd::Zero(n_), v = Eigen::VectorXd::Zero(n_);
    Eigen::VectorXd s(n_), t(n_), scratch(n_);
    double rho = 1.0, alpha = 1.0, omega = 1.0;
    const double eps2 = 1e-30 * r0.squaredNorm();
    int i = 0;
    while (r.norm() > target && i < budget) {
      double rho_new = r0.dot(r);
      if (std::abs(rho_new) < eps2) {  // r has become orthogonal to r0: restart from here
        r0 = r;
        rho_new = r.squaredNorm();
        p.setZero(), v.setZero();
        rho = alpha = omega = 1.0;
      }
      const double beta = (rho_new / rho) * (alpha / omega);
      rho = rho_new;
      p = r + beta * (p - omega * v);
      Apply(p, v, scratch);
      const double r0v = r0.dot(v);
      if (r0v == 0.0 || !std::isfinite(r0v)) return i;
      alpha = rho / r0v;
      s = r - alpha * v;
      Apply(s, t, scratch);
      const double tt = t.squaredNorm();
      omega = tt > 0.0 ? t.dot(s) / tt : 0.0;
      y += alpha * p + omega * s;
      r = s - omega * t;
      ++i;
      if (omega == 0.0) break;  // s is the residual and already (near) zero, or a breakdown
    }
    return std::max(i, r.norm() <= target ? 1 : 0);
  }

  int n_;
  const int* outer_;
  const int* inner_;
  const double* value_;
  std::vector<int> diagonal_at_;  // the value index of (i, i)
  Eigen::VectorXd inverse_diagonal_;
  bool usable_ = true;
};

Result<Eigen::VectorXd> Solve(const Eigen::SparseMatrix<double, Eigen::RowMajor>& m, const Eigen::VectorXd& b,
                              const Eigen::VectorXd& guess, double tolerance, SparseSolveStats& stats) {
  if (!m.isCompressed()) {  // the splitting reads the compressed arrays in place
    Eigen::SparseMatrix<double, Eigen::RowMajor> compressed = m;
    compressed.makeCompressed();
    return Solve(compressed, b, guess, tolerance, stats);
  }
  {
    const SplitSgsBicgstab solver(m);
    if (solver.usable())
      if (std::optional<Eigen::VectorXd> x = solver.Solve(b, guess, tolerance, 20'000, stats.iterations);
          x && x->allFinite())
        return *x;
  }
  stats.direct = true;
  // a direct solve (never needed on the gridworlds seen so far)
  const Eigen::SparseMatrix<double> col = m;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(col);
  if (lu.info() != Eigen::Success) return Error{"the policy's linear system is singular"};
  Eigen::VectorXd x = lu.solve(b);
  if (lu.info() != Eigen::Success || !x.allFinite()) return Error{"the policy's linear solve failed"};
  return x;
}

}  // namespace

Eigen::SparseMatrix<double, Eigen::RowMajor> PolicyTransitions(const TabularMdp& mdp,
                                                               const Policy& policy,
                                                               double diagonal, double scale) {
  const int S = mdp.num_states();
  const int A = mdp.num_actions();
  // compressed rows written in place (Eigen's insert() per entry cost as much as a solve's
  // iterations on the highway); each row sorted by column, a self-loop merged with the diagonal
  int64_t bound = 0;
  for (engine::StateId s = 0; s < S; ++s)
    bound += 1 + (mdp.IsTerminal(s) ? 0 : static_cast<int64_t>(mdp.transitions.Successors(s).size()));
  Eigen::SparseMatrix<double, Eigen::RowMajor> m(S, S);
  m.resizeNonZeros(static_cast<Eigen::Index>(bound));
  int* outer = m.outerIndexPtr();
  int* inner = m.innerIndexPtr();
  double* values = m.valuePtr();
  int nnz = 0;
  outer[0] = 0;
  std::vector<std::pair<engine::StateId, double>> row;
  for (engine::StateId s = 0; s < S; ++s) {
    row.clear();
    if (!mdp.IsTerminal(s)) {
      const auto succ = mdp.transitions.Successors(s);
      const int n = static_cast<int>(succ.size());
      const double* block = mdp.transitions.Block(s);
      for (int j = 0; j < n; ++j) {
        double p = 0.0;
        if (policy.IsDeterministic()) {
          p = block[policy.Action(s) * n + j];
        } else {
          for (int a = 0; a < A; ++a) p += policy.Probability(s, a) * block[a * n + j];
        }
        if (p != 0.0) row.emplace_back(succ[j], scale * p);
      }
    }
    if (diagonal != 0.0) row.emplace_back(s, diagonal);
    std::sort(row.begin(), row.end());
    for (size_t i = 0; i < row.size(); ++i) {
      double v = row[i].second;
      while (i + 1 < row.size() && row[i + 1].first == row[i].first) v += row[++i].second;
      if (v != 0.0) {
        inner[nnz] = row[i].first;
        values[nnz++] = v;
      }
    }
    outer[s + 1] = nnz;
  }
  m.resizeNonZeros(nnz);
  return m;
}

Eigen::SparseMatrix<double, Eigen::RowMajor> PolicySystem(const TabularMdp& mdp,
                                                          const Policy& policy) {
  return PolicyTransitions(mdp, policy, 1.0, -mdp.gamma);
}

Result<Eigen::VectorXd> SolveSparse(const Eigen::SparseMatrix<double, Eigen::RowMajor>& m,
                                    const Eigen::VectorXd& b, const Eigen::VectorXd& guess,
                                    double tolerance, bool transpose, SparseSolveStats* stats) {
  SparseSolveStats ignored;
  SparseSolveStats& out = stats ? *stats : ignored;
  out = {};
  if (transpose) return Solve(Eigen::SparseMatrix<double, Eigen::RowMajor>(m.transpose()), b, guess, tolerance, out);
  return Solve(m, b, guess, tolerance, out);
}

}  // namespace apprentice::engine
