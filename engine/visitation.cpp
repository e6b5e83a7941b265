#include "engine/visitation.h"

#include <Eigen/SparseLU>
#include <cmath>

#include "engine/assert.h"
#include "engine/linear_solve.h"

namespace apprentice::engine {

void PropagateVisitation(const TabularMdp& mdp, const Policy& policy, const Eigen::VectorXd& d,
                         Eigen::VectorXd& out) {
  const Transitions& t = mdp.transitions;
  const int S = mdp.num_states();
  const int A = mdp.num_actions();
  out.setZero(S);
  std::vector<double> mass;
  for (StateId s = 0; s < S; ++s) {
    const double ds = d[s];
    if (ds == 0.0 || mdp.IsTerminal(s)) continue;
    const auto succ = t.Successors(s);
    const int n = static_cast<int>(succ.size());
    const double* block = t.Block(s);
    if (policy.IsDeterministic()) {
      const double* p = block + policy.Action(s) * n;
      for (int j = 0; j < n; ++j) out[succ[j]] += ds * p[j];
      continue;
    }
    mass.assign(n, 0.0);
    for (int a = 0; a < A; ++a) {
      const double w = ds * policy.Probability(s, a);
      if (w == 0.0) continue;
      const double* p = block + a * n;
      for (int j = 0; j < n; ++j) mass[j] += w * p[j];
    }
    for (int j = 0; j < n; ++j) out[succ[j]] += mass[j];
  }
}

Result<Eigen::VectorXd> DiscountedStateVisitation(const TabularMdp& mdp, const Policy& policy,
                                                  const VisitationOptions& options) {
  const int S = mdp.num_states();
  const int A = mdp.num_actions();
  if (policy.num_states() != S || policy.num_actions() != A)
    return Error{"the policy does not match the MDP's states and actions"};
  if (!(mdp.gamma < 1.0)) return Error{"discounted visitation needs gamma < 1"};
  const Eigen::VectorXd& start = options.start.size() ? options.start : mdp.initial;
  if (start.size() != S) return Error{"the start distribution does not match the MDP"};
  const double gamma = mdp.gamma;

  if (options.method == VisitationMethod::kIterative) {
    Eigen::VectorXd d = start;
    Eigen::VectorXd next(S);
    for (int sweep = 0; sweep < options.max_sweeps; ++sweep) {
      PropagateVisitation(mdp, policy, d, next);
      next = start + gamma * next;
      const double change = (next - d).lpNorm<1>();
      d.swap(next);
      if (!(change >= options.tolerance)) return d;
    }
    return Error{"visitation did not converge within the sweep budget"};
  }

  if (options.method == VisitationMethod::kExact) {
    // BiCGSTAB–SGS scales where sparse LU's fill-in does not (docs/solvers.md, "Exact solves of
    // large worlds"); 1e-14 asks for round-off, where the solver's floor rule stops it
    Result<Eigen::VectorXd> d = SolveSparse(PolicySystem(mdp, policy), start, Eigen::VectorXd(), 1e-14,
                                            /*transpose=*/true);
    if (!d) return Error{"visitation: " + d.error().message};
    return d;
  }

  // kDirect: (I − γ P_πᵀ) d = D by sparse LU; terminal states have no outgoing mass
  const Transitions& t = mdp.transitions;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(t.NonZeros()) + S);
  for (StateId s = 0; s < S; ++s) {
    triplets.emplace_back(s, s, 1.0);
    if (mdp.IsTerminal(s)) continue;
    const auto succ = t.Successors(s);
    const int n = static_cast<int>(succ.size());
    const double* block = t.Block(s);
    for (int j = 0; j < n; ++j) {
      double p = 0.0;
      for (int a = 0; a < A; ++a) p += policy.Probability(s, a) * block[a * n + j];
      if (p != 0.0) triplets.emplace_back(succ[j], s, -gamma * p);
    }
  }
  Eigen::SparseMatrix<double> m(S, S);
  m.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  lu.compute(m);
  if (lu.info() != Eigen::Success) return Error{"visitation: I − γP_πᵀ could not be factorised"};
  Eigen::VectorXd d = lu.solve(start);
  if (lu.info() != Eigen::Success || !d.allFinite()) return Error{"visitation: the solve failed"};
  return d;
}

PolicyTable StateActionVisitation(const Eigen::VectorXd& state_visitation, const Policy& policy) {
  return state_visitation.asDiagonal() * policy.Probabilities();
}

Eigen::VectorXd FiniteHorizonStateVisitation(const TabularMdp& mdp, const TimeVaryingPolicy& policy,
                                             const Eigen::VectorXd& start, double discount,
                                             std::vector<Eigen::VectorXd>* per_step) {
  const int H = static_cast<int>(policy.steps.size());
  Eigen::VectorXd d = start.size() ? start : mdp.initial;
  APPRENTICE_ASSERT(d.size() == mdp.num_states());
  Eigen::VectorXd total = Eigen::VectorXd::Zero(d.size());
  Eigen::VectorXd next;
  if (per_step) per_step->clear();
  double weight = 1.0;
  for (int step = 0; step < H; ++step) {
    total += weight * d;
    if (per_step) per_step->push_back(d);
    if (step + 1 < H) {
      PropagateVisitation(mdp, policy.steps[step], d, next);
      d.swap(next);
    }
    weight *= discount;
  }
  return total;
}

Eigen::VectorXd FiniteHorizonStateVisitation(const TabularMdp& mdp, const Policy& policy,
                                             int horizon, const Eigen::VectorXd& start,
                                             double discount) {
  Eigen::VectorXd d = start.size() ? start : mdp.initial;
  APPRENTICE_ASSERT(d.size() == mdp.num_states());
  Eigen::VectorXd total = Eigen::VectorXd::Zero(d.size());
  Eigen::VectorXd next;
  double weight = 1.0;
  for (int step = 0; step < horizon; ++step) {
    total += weight * d;
    if (step + 1 < horizon) {
      PropagateVisitation(mdp, policy, d, next);
      d.swap(next);
    }
    weight *= discount;
  }
  return total;
}

Eigen::VectorXd FeatureExpectationsFromVisitation(const TabularMdp& mdp,
                                                  const Eigen::VectorXd& state_visitation,
                                                  const Policy& policy) {
  Eigen::VectorXd mu = mdp.state_features.transpose() * state_visitation;
  if (mdp.HasStateActionFeatures()) {
    const PolicyTable dsa = StateActionVisitation(state_visitation, policy);
    // row-major S × A flattens to the s·A + a order of the state-action feature rows
    const Eigen::Map<const Eigen::VectorXd> flat(dsa.data(), dsa.size());
    mu += mdp.state_action_features.transpose() * flat;
  }
  return mu;
}

Result<Eigen::VectorXd> FeatureExpectations(const TabularMdp& mdp, const Policy& policy,
                                            const VisitationOptions& options) {
  Result<Eigen::VectorXd> d = DiscountedStateVisitation(mdp, policy, options);
  if (!d) return d.error();
  return FeatureExpectationsFromVisitation(mdp, *d, policy);
}

}  // namespace apprentice::engine
