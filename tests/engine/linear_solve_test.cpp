#include "engine/linear_solve.h"

#include <gtest/gtest.h>

#include <Eigen/SparseLU>

#include "engine/rng.h"
#include "tests/engine/test_mdps.h"

namespace apprentice::engine {
namespace {

using RowMajor = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// the reference: Eigen's sparse LU on the same system (a direct solve, nothing shared with the
// iterative path but the matrix)
Eigen::VectorXd DirectSolve(const RowMajor& m, const Eigen::VectorXd& b, bool transpose) {
  const Eigen::SparseMatrix<double> col = transpose ? Eigen::SparseMatrix<double>(m.transpose())
                                                    : Eigen::SparseMatrix<double>(m);
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(col);
  EXPECT_EQ(lu.info(), Eigen::Success);
  return lu.solve(b);
}

double RelativeResidual(const RowMajor& m, const Eigen::VectorXd& x, const Eigen::VectorXd& b, bool transpose) {
  const Eigen::VectorXd mx = transpose ? Eigen::VectorXd(m.transpose() * x) : Eigen::VectorXd(m * x);
  return (b - mx).norm() / b.norm();
}

Policy RandomDeterministic(int S, int A, uint64_t seed) {
  Rng rng(seed);
  std::vector<engine::ActionId> actions(static_cast<size_t>(S));
  for (auto& a : actions) a = static_cast<engine::ActionId>(rng.UniformInt(A));
  return Policy::Deterministic(std::move(actions), A);
}

// (I − γP_π) x = b and its transpose, deterministic and stochastic policies, terminal rows, from
// zero and from a guess: the true residual meets the tolerance and x is the direct solve's
TEST(SolveSparse, PolicySystemsMatchTheDirectSolveToTheTolerance) {
  for (const double gamma : {0.9, 0.99, 0.999}) {
    engine::TabularMdp mdp = engine::testing::RandomMdp(400, 4, 3, 2, gamma, 7);
    mdp.terminal.assign(400, 0);
    for (int s = 0; s < 400; s += 37) mdp.terminal[static_cast<size_t>(s)] = 1;
    const Policy deterministic = RandomDeterministic(400, 4, 11);
    const Policy uniform = Policy::Uniform(400, 4);
    for (const Policy* policy : {&deterministic, &uniform}) {
      const RowMajor m = PolicySystem(mdp, *policy);
      for (const bool transpose : {false, true}) {
        SCOPED_TRACE(::testing::Message() << "gamma " << gamma << (policy == &uniform ? " uniform" : " deterministic")
                                        << (transpose ? " transposed" : ""));
        const Eigen::VectorXd b = engine::testing::RandomVector(400, 3);
        const Eigen::VectorXd reference = DirectSolve(m, b, transpose);
        const double scale = reference.cwiseAbs().maxCoeff();
        for (const double tolerance : {1e-7, 1e-13}) {
          SparseSolveStats stats;
          const Eigen::VectorXd x = SolveSparse(m, b, Eigen::VectorXd(), tolerance, transpose, &stats).value();
          EXPECT_FALSE(stats.direct);  // the iterative path got there, not the fallback
          EXPECT_GT(stats.iterations, 0);
          EXPECT_LT(stats.iterations, 200);
          EXPECT_LE(RelativeResidual(m, x, b, transpose), tolerance);
          // ‖x − x*‖ ≤ ‖(I − γP)⁻¹‖ ‖r‖, and ‖(I − γP)⁻¹‖∞ ≤ 1/(1 − γ)
          EXPECT_LT((x - reference).cwiseAbs().maxCoeff(), 2e3 * tolerance * scale / (1.0 - gamma));
        }
        // a warm start near the answer, and one far from it
        const Eigen::VectorXd near = reference + 1e-6 * engine::testing::RandomVector(400, 5);
        const Eigen::VectorXd far = 1e3 * engine::testing::RandomVector(400, 6);
        for (const Eigen::VectorXd* guess : {&near, &far}) {
          SparseSolveStats stats;
          const Eigen::VectorXd x = SolveSparse(m, b, *guess, 1e-13, transpose, &stats).value();
          EXPECT_FALSE(stats.direct);
          EXPECT_LE(RelativeResidual(m, x, b, transpose), 1e-13);
        }
      }
    }
  }
}

// a tolerance below what double precision can reach (1e-13 on an occupancy whose ‖D‖ is small
// does this on a 128² world): the solve stops where the residual stalls at the round-off floor,
// iteratively and as accurate as the direct solve, instead of running to the iteration cap
TEST(SolveSparse, ATolerancePastRoundOffStopsAtTheFloor) {
  const engine::TabularMdp mdp = engine::testing::RandomMdp(2000, 4, 3, 2, 0.99, 8);
  const RowMajor m = PolicySystem(mdp, RandomDeterministic(2000, 4, 9));
  SparseSolveStats stats;
  const Eigen::VectorXd d = SolveSparse(m, mdp.initial, Eigen::VectorXd(), 1e-19, true, &stats).value();
  EXPECT_FALSE(stats.direct);
  EXPECT_LT(stats.iterations, 1000);
  const Eigen::VectorXd reference = DirectSolve(m, mdp.initial, true);
  EXPECT_LT(RelativeResidual(m, d, mdp.initial, true), 1e-13);
  EXPECT_LT((d - reference).cwiseAbs().maxCoeff(), 1e-12 * reference.cwiseAbs().maxCoeff());
}

// a guess that already solves the system comes back unchanged; b = 0 gives x = 0
TEST(SolveSparse, AnExactGuessAndAZeroRightHandSide) {
  const engine::TabularMdp mdp = engine::testing::RandomMdp(60, 3, 2, 2, 0.95, 2);
  const RowMajor m = PolicySystem(mdp, RandomDeterministic(60, 3, 1));
  const Eigen::VectorXd b = engine::testing::RandomVector(60, 4);
  const Eigen::VectorXd exact = DirectSolve(m, b, false);
  ASSERT_LE(RelativeResidual(m, exact, b, false), 1e-14);
  SparseSolveStats stats;
  EXPECT_EQ(SolveSparse(m, b, exact, 1e-13, false, &stats).value(), exact);
  EXPECT_EQ(stats.iterations, 0);
  EXPECT_EQ(SolveSparse(m, Eigen::VectorXd::Zero(60), exact, 1e-13).value(), Eigen::VectorXd::Zero(60));
}

// a zero on the diagonal (no Gauss–Seidel splitting) falls back to the direct solve; a singular
// system is an error, not a wrong answer
TEST(SolveSparse, AZeroDiagonalFallsBackAndASingularSystemFails) {
  RowMajor swap(2, 2);
  swap.insert(0, 1) = 1.0;
  swap.insert(1, 0) = 2.0;
  swap.makeCompressed();
  SparseSolveStats stats;
  const Eigen::VectorXd x = SolveSparse(swap, Eigen::Vector2d(3.0, 4.0), Eigen::VectorXd(), 1e-13, false, &stats).value();
  EXPECT_TRUE(stats.direct);
  EXPECT_NEAR(x[0], 2.0, 1e-15);
  EXPECT_NEAR(x[1], 3.0, 1e-15);

  RowMajor singular(2, 2);
  singular.insert(0, 0) = 1.0;
  singular.insert(0, 1) = 1.0;
  singular.insert(1, 0) = 1.0;
  singular.insert(1, 1) = 1.0;
  singular.makeCompressed();
  EXPECT_FALSE(SolveSparse(singular, Eigen::Vector2d(1.0, 0.0), Eigen::VectorXd(), 1e-13).ok());
}

}  // namespace
}  // namespace apprentice::engine
