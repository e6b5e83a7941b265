#pragma once
// Sparse linear systems of a policy: (I − γP_π) V = b (evaluation) and (I − γP_πᵀ) d = D
// (occupancy), solved by BiCGSTAB warm-started from a guess, with a sparse LU fallback. Shared by
// the engine's exact evaluation (solvers.h) and occupancy (visitation.h) and the learners' planners. Terminal rows are the identity (V(s) = b(s); occupancy stops there).

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "engine/mdp.h"
#include "engine/policy.h"
#include "engine/result.h"

namespace apprentice::engine {

/// diagonal·I + scale·P_π, row-major (terminal rows: P_π = 0, so diagonal·I there); P_π alone
/// with (0, 1).
Eigen::SparseMatrix<double, Eigen::RowMajor> PolicyTransitions(const TabularMdp& mdp,
                                                               const Policy& policy,
                                                               double diagonal = 0.0,
                                                               double scale = 1.0);

/// I − γ P_π, row-major; `policy` may be deterministic or stochastic.
Eigen::SparseMatrix<double, Eigen::RowMajor> PolicySystem(const TabularMdp& mdp,
                                                          const Policy& policy);

/// How a solve went: BiCGSTAB's iterations, or the direct (sparse LU) fallback.
struct SparseSolveStats {
  int iterations = 0;
  bool direct = false;
};

/// Solves m x = b (or mᵀ x = b when `transpose`) to a true relative residual ‖b − m x‖ ≤
/// tolerance ‖b‖ (or, where double precision cannot show one that small, until the residual stalls
/// at the round-off floor of computing it), starting from `guess` when it has the right size:
/// BiCGSTAB with a symmetric Gauss–Seidel preconditioner, sparse LU when that breaks down or a
/// diagonal entry is zero.
Result<Eigen::VectorXd> SolveSparse(const Eigen::SparseMatrix<double, Eigen::RowMajor>& m,
                                    const Eigen::VectorXd& b, const Eigen::VectorXd& guess,
                                    double tolerance, bool transpose = false,
                                    SparseSolveStats* stats = nullptr);

}  // namespace apprentice::engine
