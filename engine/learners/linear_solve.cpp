#include "engine/learners/linear_solve.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseLU>
#include <algorithm>
#include <vector>

namespace apprentice::learners {
namespace {

template <typename Matrix>
Result<Eigen::VectorXd> Solve(const Matrix& m, const Eigen::VectorXd& b, const Eigen::VectorXd& guess,
                              double tolerance) {
  Eigen::BiCGSTAB<Matrix> solver;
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
  Eigen::SparseMatrix<double, Eigen::RowMajor> m(S, S);
  Eigen::VectorXi per_row(S);
  for (engine::StateId s = 0; s < S; ++s)
    per_row[s] = mdp.IsTerminal(s) ? 1 : static_cast<int>(mdp.transitions.Successors(s).size()) + 1;
  m.reserve(per_row);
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
    // merge a self-loop with the diagonal, then insert in column order (fast: reserved, sorted)
    for (size_t i = 0; i < row.size(); ++i) {
      double v = row[i].second;
      while (i + 1 < row.size() && row[i + 1].first == row[i].first) v += row[++i].second;
      if (v != 0.0) m.insert(s, row[i].first) = v;
    }
  }
  m.makeCompressed();
  return m;
}

Eigen::SparseMatrix<double, Eigen::RowMajor> PolicySystem(const engine::TabularMdp& mdp,
                                                          const engine::Policy& policy) {
  return PolicyTransitions(mdp, policy, 1.0, -mdp.gamma);
}

Result<Eigen::VectorXd> SolveSparse(const Eigen::SparseMatrix<double, Eigen::RowMajor>& m,
                                    const Eigen::VectorXd& b, const Eigen::VectorXd& guess,
                                    double tolerance, bool transpose) {
  if (transpose) return Solve(Eigen::SparseMatrix<double>(m.transpose()), b, guess, tolerance);
  return Solve(m, b, guess, tolerance);
}

}  // namespace apprentice::learners
