#pragma once
// One Bellman backup of a non-terminal state, Q(s, ·) = R(s, ·) + γ Σ_j P(s_j | s, ·) V(s_j), over
// the MDP's per-state transition block (docs/solvers.md). Shared by the policy-iteration solvers
// (engine/modified_policy_iteration.cpp, engine/learners/tabular_planner.cpp); value iteration's
// sweeps keep their own fused loops.

#include <Eigen/Core>

#include "engine/mdp.h"

namespace apprentice::engine {

/// Writes Q(s, a) for every action into q[0 .. A); s must not be terminal.
inline void BackupStateQ(const TabularMdp& mdp, const Reward& r, const Eigen::VectorXd& v, StateId s, double* q) {
  const auto succ = mdp.transitions.Successors(s);
  const int n = static_cast<int>(succ.size());
  const int A = mdp.num_actions();
  const double* block = mdp.transitions.Block(s);
  for (int a = 0; a < A; ++a) {
    double acc = 0.0;
    for (int j = 0; j < n; ++j) acc += block[a * n + j] * v[succ[j]];
    q[a] = r.At(s, a, A) + mdp.gamma * acc;
  }
}

}  // namespace apprentice::engine
