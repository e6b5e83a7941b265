#include "engine/learners/linear_solve.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseLU>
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

Eigen::SparseMatrix<double, Eigen::RowMajor> PolicySystem(const engine::TabularMdp& mdp,
                                                          const engine::Policy& policy) {
  const int S = mdp.num_states();
  const int A = mdp.num_actions();
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(S) * 6);
  std::vector<double> row;
  for (engine::StateId s = 0; s < S; ++s) {
    if (mdp.IsTerminal(s)) {
      triplets.emplace_back(s, s, 1.0);
      continue;
    }
    const auto succ = mdp.transitions.Successors(s);
    const int n = static_cast<int>(succ.size());
    const double* block = mdp.transitions.Block(s);
    row.assign(n, 0.0);
    if (policy.IsDeterministic()) {
      const double* p = block + policy.Action(s) * n;
      for (int j = 0; j < n; ++j) row[j] = p[j];
    } else {
      for (int a = 0; a < A; ++a) {
        const double pa = policy.Probability(s, a);
        if (pa == 0.0) continue;
        for (int j = 0; j < n; ++j) row[j] += pa * block[a * n + j];
      }
    }
    double diag = 1.0;
    for (int j = 0; j < n; ++j) {
      if (row[j] == 0.0) continue;
      if (succ[j] == s) diag -= mdp.gamma * row[j];
      else triplets.emplace_back(s, succ[j], -mdp.gamma * row[j]);
    }
    triplets.emplace_back(s, s, diag);
  }
  Eigen::SparseMatrix<double, Eigen::RowMajor> m(S, S);
  m.setFromTriplets(triplets.begin(), triplets.end());
  return m;
}

Result<Eigen::VectorXd> SolveSparse(const Eigen::SparseMatrix<double, Eigen::RowMajor>& m,
                                    const Eigen::VectorXd& b, const Eigen::VectorXd& guess,
                                    double tolerance, bool transpose) {
  if (transpose) return Solve(Eigen::SparseMatrix<double>(m.transpose()), b, guess, tolerance);
  return Solve(m, b, guess, tolerance);
}

}  // namespace apprentice::learners
