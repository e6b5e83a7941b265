#include "engine/learners/linear_solve.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseLU>
#include <algorithm>
#include <vector>

namespace apprentice::learners {
namespace {

// Symmetric Gauss–Seidel preconditioner M = (D + L) D⁻¹ (D + U) of m = D + L + U (Saad 2003,
// §10.2): applying M⁻¹ is one forward and one backward substitution through m's own entries, no
// factorisation. Policy systems suit it: much of P_π's mass lies on one side of the diagonal in
// the states' order (the highway's cars only move back, so a successor mostly has a smaller
// index), and each sweep carries value along all of it at once, where the diagonal (Jacobi)
// preconditioner moves it one transition per iteration. The interface is Eigen's preconditioner
// concept (Eigen/IterativeLinearSolvers, DiagonalPreconditioner).
class SymmetricGaussSeidel {
 public:
  using Scalar = double;
  using StorageIndex = int;
  enum { ColsAtCompileTime = Eigen::Dynamic, MaxColsAtCompileTime = Eigen::Dynamic };
  SymmetricGaussSeidel() = default;
  template <typename MatType>
  explicit SymmetricGaussSeidel(const MatType& m) { compute(m); }
  Eigen::Index rows() const { return rows_; }
  Eigen::Index cols() const { return rows_; }
  template <typename MatType>
  SymmetricGaussSeidel& analyzePattern(const MatType&) { return *this; }
  template <typename MatType>
  SymmetricGaussSeidel& factorize(const MatType& m) { return compute(m); }
  template <typename MatType>
  SymmetricGaussSeidel& compute(const MatType& m) {
    static_assert(MatType::IsRowMajor, "SolveSparse hands BiCGSTAB row-major matrices");
    // the solver's matrix outlives its solves: read its compressed arrays in place
    if (m.isCompressed()) {
      rows_ = static_cast<int>(m.rows());
      outer_ = m.outerIndexPtr(), inner_ = m.innerIndexPtr(), value_ = m.valuePtr();
    } else {
      copy_ = m;
      copy_.makeCompressed();
      rows_ = static_cast<int>(copy_.rows());
      outer_ = copy_.outerIndexPtr(), inner_ = copy_.innerIndexPtr(), value_ = copy_.valuePtr();
    }
    const int n = rows_;
    diagonal_at_.resize(n);
    inverse_diagonal_.resize(n);
    ok_ = true;
    for (int i = 0; i < n; ++i) {  // rows are sorted: L, then the diagonal, then U
      const int* begin = inner_ + outer_[i];
      const int* end = inner_ + outer_[i + 1];
      const int* at = std::lower_bound(begin, end, i);
      diagonal_at_[i] = static_cast<int>(at - inner_);
      const double d = at != end && *at == i ? value_[diagonal_at_[i]] : 0.0;
      ok_ = ok_ && d != 0.0;
      inverse_diagonal_[i] = d != 0.0 ? 1.0 / d : 0.0;
    }
    return *this;
  }
  template <typename Rhs>
  Eigen::VectorXd solve(const Rhs& b) const {
    const int n = rows_;
    const int* outer = outer_;
    const int* inner = inner_;
    const double* value = value_;
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i) {  // (D + L) y = b
      double acc = b[i];
      for (int k = outer[i]; k < diagonal_at_[i]; ++k) acc -= value[k] * x[inner[k]];
      x[i] = acc * inverse_diagonal_[i];
    }
    for (int i = n - 1; i >= 0; --i) {  // (D + U) x = D y
      double acc = 0.0;
      for (int k = diagonal_at_[i] + 1; k < outer[i + 1]; ++k) acc += value[k] * x[inner[k]];
      x[i] -= acc * inverse_diagonal_[i];
    }
    return x;
  }
  Eigen::ComputationInfo info() const { return ok_ ? Eigen::Success : Eigen::NumericalIssue; }

 private:
  int rows_ = 0;
  const int* outer_ = nullptr;
  const int* inner_ = nullptr;
  const double* value_ = nullptr;
  Eigen::SparseMatrix<double, Eigen::RowMajor> copy_;  // an uncompressed input, compressed
  std::vector<int> diagonal_at_;  // the value index of (i, i)
  Eigen::VectorXd inverse_diagonal_;
  bool ok_ = false;
};

template <typename Matrix>
Result<Eigen::VectorXd> Solve(const Matrix& m, const Eigen::VectorXd& b, const Eigen::VectorXd& guess,
                              double tolerance) {
  Eigen::BiCGSTAB<Matrix, SymmetricGaussSeidel> solver;
  solver.setTolerance(tolerance);
  solver.setMaxIterations(20'000);
  solver.compute(m);
  Eigen::VectorXd x;
  if (guess.size() == b.size()) x = solver.solveWithGuess(b, guess);
  else x = solver.solve(b);
  if (solver.info() == Eigen::Success && x.allFinite()) return x;
  // a direct solve (never needed on the gridworlds seen so far)
  const Eigen::SparseMatrix<double> col = m;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(col);
  if (lu.info() != Eigen::Success) return Error{"the policy's linear system is singular"};
  x = lu.solve(b);
  if (lu.info() != Eigen::Success || !x.allFinite()) return Error{"the policy's linear solve failed"};
  return x;
}

}  // namespace

Eigen::SparseMatrix<double, Eigen::RowMajor> PolicyTransitions(const engine::TabularMdp& mdp,
                                                               const engine::Policy& policy,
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

Eigen::SparseMatrix<double, Eigen::RowMajor> PolicySystem(const engine::TabularMdp& mdp,
                                                          const engine::Policy& policy) {
  return PolicyTransitions(mdp, policy, 1.0, -mdp.gamma);
}

Result<Eigen::VectorXd> SolveSparse(const Eigen::SparseMatrix<double, Eigen::RowMajor>& m,
                                    const Eigen::VectorXd& b, const Eigen::VectorXd& guess,
                                    double tolerance, bool transpose) {
  if (transpose) return Solve(Eigen::SparseMatrix<double, Eigen::RowMajor>(m.transpose()), b, guess, tolerance);
  return Solve(m, b, guess, tolerance);
}

}  // namespace apprentice::learners
