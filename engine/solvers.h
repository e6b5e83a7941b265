#pragma once
// Dynamic-programming solvers on a TabularMdp (conventions in mdp.h).
//
// Stopping rule of the discounted iterative solvers: stop after the first sweep k whose Bellman
// residual max_s |V_k(s) − V_{k−1}(s)| is below `tolerance` (strictly). Both the Jacobi and the
// Gauss–Seidel sweeps are γ-contractions in the sup norm, so then ‖V_k − V*‖∞ ≤ γ·residual/(1−γ)
// (reported as `error_bound`).

#include <Eigen/Core>
#include <stop_token>
#include <vector>

#include "engine/mdp.h"
#include "engine/policy.h"

namespace apprentice::engine {

/// Jacobi: every state is backed up from the previous sweep's values (parallel over states, and
/// the same values for any number of threads). Gauss–Seidel: states are backed up in place in
/// index order (sequential; fewer sweeps when values flow towards lower indices).
enum class SweepOrder { kJacobi, kGaussSeidel };

struct ValueIterationOptions {
  double tolerance = 1e-6;  ///< Bellman residual (sup norm) below which the solver stops
  int max_sweeps = 1'000'000;
  SweepOrder order = SweepOrder::kJacobi;
  /// Worker threads for Jacobi sweeps; 0: every hardware thread when S ≥ 8192, else one.
  int threads = 0;
  Eigen::VectorXd initial_values;  ///< warm start V_0; empty: zeros
  /// Greedy ties: the lowest action id with Q(s, a) ≥ max_b Q(s, b) − tie_tolerance. Negative:
  /// twice the error bound of the stopping rule, so exact ties are broken the same way every run.
  double tie_tolerance = -1.0;
  std::stop_token stop;  ///< polled between sweeps
};

/// What an iterative discounted solve produced (shared by the hard and the soft solver).
struct IterativeSolve {
  Eigen::VectorXd values;  ///< V
  PolicyTable q;           ///< Q(s, a), S × A (terminal rows hold r(s))
  int sweeps = 0;
  double residual = 0.0;     ///< Bellman residual of the last sweep
  double error_bound = 0.0;  ///< γ·residual/(1−γ) ≥ ‖V − V*‖∞
  bool converged = false;
  bool cancelled = false;
};

struct ValueIterationResult : IterativeSolve {
  Policy greedy;  ///< deterministic, ties broken as in the options
};

/// Optimal values and a greedy policy of the discounted MDP (γ < 1) under `reward`.
ValueIterationResult SolveValueIteration(const TabularMdp& mdp, const Reward& reward,
                                         const ValueIterationOptions& options = {});

/// Soft (maximum causal entropy) value iteration: Q(s, a) = R(s, a) + γ Σ P V(s'),
/// V(s) = log Σ_a exp Q(s, a) (max-shifted), π(a|s) = exp(Q(s, a) − V(s)). Same stopping rule.
struct SoftValueIterationResult : IterativeSolve {
  Policy policy;  ///< stochastic
};
SoftValueIterationResult SolveSoftValueIteration(const TabularMdp& mdp, const Reward& reward,
                                                 const ValueIterationOptions& options = {});

/// Backups of the finite-horizon solver.
enum class Backup {
  kMax,             ///< V_t(s) = max_a Q_t(s, a)
  kSoftCausal,      ///< V_t(s) = log Σ_a exp Q_t(s, a), Q_t = R + γ E[V_{t+1}(s')]
  kSoftOptimistic,  ///< Ziebart 2008 Alg. 1: Q_t = R + log E[exp(γ V_{t+1}(s'))] (non-causal)
};

/// Finite-horizon solution: values[t] for t = 0..H (values[H] = 0, or r(s) at terminals) and the
/// policy acting at t = 0..H−1 (deterministic for kMax, else stochastic).
struct FiniteHorizonResult {
  std::vector<Eigen::VectorXd> values;
  TimeVaryingPolicy policy;
};
/// H = horizon steps; reward collected at t = 0..H−1 with weight discount^t.
FiniteHorizonResult SolveFiniteHorizon(const TabularMdp& mdp, const Reward& reward, int horizon,
                                       Backup backup, double discount = 1.0);

/// Exact policy evaluation: solves (I − γ P_π) V = R_π to round-off (a relative residual of 1e-14
/// or its round-off floor; SolveSparse in engine/linear_solve.h, sparse LU where BiCGSTAB fails),
/// from `guess` when it has S entries (terminal rows: V(s) = r(s)). Requires γ < 1 or every
/// policy path to end at a terminal.
Result<Eigen::VectorXd> EvaluatePolicy(const TabularMdp& mdp, const Reward& reward,
                                       const Policy& policy, const Eigen::VectorXd& guess = {});

struct PolicyIterationOptions {
  /// Ties: actions whose Q lies within relative_band × max(1, ‖V‖∞) of the best are equal (the
  /// lowest id wins); 1e-10 of the value scale, far above round-off, far below any real preference.
  double relative_band = 1e-10;
  int max_improvements = 10'000;
  std::stop_token stop;
};

struct PolicyIterationResult {
  Eigen::VectorXd values;  ///< V^π of the returned policy, exact (sparse LU)
  PolicyTable q;           ///< Q(s, a) under those values
  Policy greedy;           ///< deterministic; ties broken canonically (lowest id within the band)
  int improvements = 0;    ///< policy improvement steps after value iteration's warm start
  double band = 0.0;       ///< the absolute tie band used
  double residual = 0.0;   ///< Bellman residual of `values` (certifies optimality)
};

/// An exact expert: Howard's policy iteration from value iteration's greedy policy to a policy no
/// action improves on by more than the band (policy_iteration.cpp), so its demonstrations and μ
/// repeat to round-off across runs and solver settings. Fails on γ ≥ 1 or a stop request.
Result<PolicyIterationResult> SolvePolicyIteration(const TabularMdp& mdp, const Reward& reward,
                                                   const PolicyIterationOptions& options = {});

/// How (modified) policy iteration evaluates each policy π_k.
enum class PolicyEvaluation {
  /// Exact: (I − γP_π)V = R_π by Eigen's SparseLU. The pattern (every successor of every state,
  /// whatever the action) is the same for all policies, so it is analysed once per solve and each
  /// policy costs one numeric factorisation. Suits grids; a state space with 3-D-like coupling
  /// (the highway's traffic) fills in badly: use kIterative there.
  kSparseLU,
  /// BiCGSTAB (diagonal preconditioner) to a relative residual of `evaluation_tolerance`,
  /// started from the previous values.
  kIterative,
  /// Modified policy iteration (Puterman & Shin 1978): `evaluation_sweeps` Gauss–Seidel sweeps
  /// of V ← R_π + γP_πV from the previous values, in decreasing order of value, alternating the
  /// direction.
  kSweeps,
};

struct ModifiedPolicyIterationOptions {
  /// The stopping rule of value iteration: stop at the first improvement step whose Bellman
  /// residual ‖TV − V‖∞ of the evaluated values is below `tolerance` (strictly); the result is
  /// TV, so ‖TV − V*‖∞ ≤ γ·residual/(1−γ) (`error_bound`), whatever the evaluation's accuracy.
  double tolerance = 1e-6;
  /// The tie rule of value iteration (ValueIterationOptions::tie_tolerance): negative means twice
  /// the error bound plus 1e-12·(1 + ‖V‖∞).
  double tie_tolerance = -1.0;
  PolicyEvaluation evaluation = PolicyEvaluation::kSparseLU;
  double evaluation_tolerance = 1e-14;  ///< kIterative: relative residual
  int evaluation_sweeps = 30;           ///< kSweeps: sweeps per evaluation
  int max_improvements = 10'000;
  /// Warm start: π_0 (S actions). Empty: greedy on `initial_values` (zeros when empty too).
  std::vector<ActionId> initial_policy;
  Eigen::VectorXd initial_values;  ///< starting guess of the iterative evaluations
  std::stop_token stop;            ///< polled between improvement steps
};

struct ModifiedPolicyIterationResult : ValueIterationResult {
  int improvements = 0;  ///< policy evaluations done (`sweeps` counts the same)
};

/// Optimal values and a greedy policy by policy iteration (Howard 1960; Puterman 2005 §6.4–6.5),
/// with value iteration's stopping rule, error bound and tie rule, so its result equals
/// SolveValueIteration's to within both error bounds (modified_policy_iteration.cpp). An
/// improvement switches π(s) only where another action gains more than 1e-12·(1 + ‖V‖∞), so
/// exact ties never make it cycle. Fails (converged = false) on a NaN reward or the step budget.
ModifiedPolicyIterationResult SolveModifiedPolicyIteration(const TabularMdp& mdp, const Reward& reward,
                                                           const ModifiedPolicyIterationOptions& options = {});

/// Bellman residual max_s |(T V)(s) − V(s)| of the optimality operator (a test of any V).
double BellmanResidual(const TabularMdp& mdp, const Reward& reward, const Eigen::VectorXd& values);

}  // namespace apprentice::engine
