#pragma once
// State and state-action visitation, and exact feature expectations μ(π).
//
// Discounted occupancy: d(s) = Σ_t γ^t Pr(s_t = s | s_0 ~ D, π), the solution of
// (I − γ P_πᵀ) d = D; mass reaching a terminal state is counted there once and then leaves, so
// Σ d = 1/(1−γ) exactly when no terminal state is reachable. μ(π) = Φᵀ d + Φ_saᵀ (d ⊙ π), unscaled
// (each component in [0, 1/(1−γ)] for φ ∈ [0, 1]); multiply by (1−γ) for Abbeel & Ng's scaling.

#include <Eigen/Core>
#include <stop_token>
#include <vector>

#include "engine/mdp.h"
#include "engine/policy.h"

namespace apprentice::engine {

enum class VisitationMethod {
  kExact,      ///< (I − γ P_πᵀ) d = D to round-off: SolveSparse (engine/linear_solve.h) to a relative
               ///< residual of 1e-14 or its round-off floor; sparse LU where that fails
  kDirect,     ///< sparse LU of (I − γ P_πᵀ) (COLAMD); fill-in makes it slow and large past ~10⁵ states
  kIterative,  ///< d ← D + γ P_πᵀ d until the L1 change is below tolerance (error ≤ γ·change/(1−γ))
};

struct VisitationOptions {
  VisitationMethod method = VisitationMethod::kExact;
  double tolerance = 1e-12;  ///< kIterative only
  int max_sweeps = 1'000'000;
  Eigen::VectorXd start;  ///< start distribution; empty: the MDP's
};

/// Discounted state occupancy d (γ = mdp.gamma < 1).
Result<Eigen::VectorXd> DiscountedStateVisitation(const TabularMdp& mdp, const Policy& policy,
                                                  const VisitationOptions& options = {});

/// d(s, a) = d(s) π(a|s), S × A.
PolicyTable StateActionVisitation(const Eigen::VectorXd& state_visitation, const Policy& policy);

/// Σ_{t<H} discount^t D_t with D_0 = start (empty: the MDP's) and
/// D_{t+1}(s') = Σ_{s non-terminal} Σ_a D_t(s) π_t(a|s) P(s'|s, a). `per_step`, when given,
/// receives D_0..D_{H−1}. A stationary policy is the TimeVaryingPolicy overload's special case.
Eigen::VectorXd FiniteHorizonStateVisitation(const TabularMdp& mdp, const TimeVaryingPolicy& policy,
                                             const Eigen::VectorXd& start = {},
                                             double discount = 1.0,
                                             std::vector<Eigen::VectorXd>* per_step = nullptr);
Eigen::VectorXd FiniteHorizonStateVisitation(const TabularMdp& mdp, const Policy& policy,
                                             int horizon, const Eigen::VectorXd& start = {},
                                             double discount = 1.0);

/// One step of the forward recursion: out(s') = Σ_{s non-terminal} Σ_a d(s) π(a|s) P(s'|s, a).
void PropagateVisitation(const TabularMdp& mdp, const Policy& policy, const Eigen::VectorXd& d,
                         Eigen::VectorXd& out);

/// μ = Φᵀ d + Φ_saᵀ (d ⊙ π) for a state visitation d produced by `policy`.
Eigen::VectorXd FeatureExpectationsFromVisitation(const TabularMdp& mdp,
                                                  const Eigen::VectorXd& state_visitation,
                                                  const Policy& policy);

/// Exact discounted feature expectations μ(π), unscaled.
Result<Eigen::VectorXd> FeatureExpectations(const TabularMdp& mdp, const Policy& policy,
                                            const VisitationOptions& options = {});

}  // namespace apprentice::engine
