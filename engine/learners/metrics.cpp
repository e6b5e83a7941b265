#include "engine/learners/metrics.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/linear_solve.h"
#include "engine/solvers.h"
#include "engine/visitation.h"

namespace apprentice::learners {

namespace {

// value iteration for the optimal policy under w*: tight, so the Q tolerance below is far above
// the solver's error and exact ties are found as ties
constexpr double kSolverTolerance = 1e-10;
constexpr double kMinQTolerance = 1e-8;

std::string Size(Eigen::Index n) { return std::to_string(static_cast<long long>(n)); }

// Above this many states the discounted occupancy (I − γP_πᵀ) d = D is solved by BiCGSTAB to a
// relative residual of 1e-13, as the planners do (linear_solve.h), not by the sparse LU of
// engine::DiscountedStateVisitation: on the highway's 29,376 states the LU fills in (the traffic
// couples the lanes) and a report's metrics of five policies took about a minute. Below it, the
// LU stays: exact to round-off on the small worlds the tests derive by hand.
constexpr int kIterativeAboveStates = 20000;

Result<Eigen::VectorXd> Occupancy(const engine::TabularMdp& mdp, const engine::Policy& policy) {
  if (mdp.num_states() <= kIterativeAboveStates) return engine::DiscountedStateVisitation(mdp, policy);
  return engine::SolveSparse(engine::PolicySystem(mdp, policy), mdp.initial, Eigen::VectorXd(), 1e-13, /*transpose=*/true);
}

Result<Eigen::VectorXd> Mu(const engine::TabularMdp& mdp, const engine::Policy& policy) {
  Result<Eigen::VectorXd> d = Occupancy(mdp, policy);
  if (!d) return d.error();
  return engine::FeatureExpectationsFromVisitation(mdp, *d, policy);
}

}  // namespace

Result<LearnedMetrics> ComputeMetrics(const engine::TabularMdp& mdp, const Eigen::VectorXd& mu_expert,
                                      const LearnedResult& learned,
                                      const Eigen::VectorXd& true_weights, bool scaled) {
  const int S = mdp.num_states(), A = mdp.num_actions(), k = mdp.num_features();
  const size_t n = learned.policies.size();
  // inputs
  if (n == 0) return Error{"the learned result holds no policy to evaluate"};
  if (learned.lambda.size() != static_cast<Eigen::Index>(n))
    return Error{"the learned result has " + Size(learned.lambda.size()) + " mixture weights for " +
                 Size(static_cast<Eigen::Index>(n)) + " policies"};
  if (!learned.lambda.allFinite() || learned.lambda.minCoeff() < -1e-12 ||
      std::abs(learned.lambda.sum() - 1.0) > 1e-6)
    return Error{"the learned mixture weights are not on the simplex (non-negative, summing to 1)"};
  if (mu_expert.size() != k)
    return Error{"mu_E has " + Size(mu_expert.size()) + " features, the MDP " + Size(k)};
  if (true_weights.size() != 0 && true_weights.size() != k)
    return Error{"the true weights have " + Size(true_weights.size()) + " features, the MDP " + Size(k)};
  for (size_t j = 0; j < n; ++j) {
    const auto& p = learned.policies[j];
    if (!p) return Error{"learned policy " + std::to_string(j) + " is missing"};
    if (p->num_states() != S || p->num_actions() != A)
      return Error{"learned policy " + std::to_string(j) + " has " + std::to_string(p->num_states()) + " states × " +
                   std::to_string(p->num_actions()) + " actions, the MDP " + std::to_string(S) + " × " +
                   std::to_string(A)};
  }
  const double scale = scaled ? 1.0 - mdp.gamma : 1.0;

  // exact μ of every component; the mixture is drawn once at t = 0, so μ_mix = Σ λ_j μ(π_j)
  Eigen::VectorXd mu_mix = Eigen::VectorXd::Zero(k);
  for (size_t j = 0; j < n; ++j) {
    const double lambda = learned.lambda[static_cast<Eigen::Index>(j)];
    if (lambda == 0.0) continue;
    auto mu = Mu(mdp, *learned.policies[j]);
    if (!mu.ok()) return Error{"evaluating learned policy " + std::to_string(j) + ": " + mu.error().message};
    mu_mix += lambda * scale * *mu;
  }
  LearnedMetrics m;
  const Eigen::VectorXd gap = mu_expert - mu_mix;
  m.mu_distance_l2 = gap.norm();
  m.mu_distance_linf = k ? gap.cwiseAbs().maxCoeff() : 0.0;
  m.mu_mix = mu_mix;
  if (true_weights.size() == 0) return m;

  // the optimal policy under w* and its Q
  engine::ValueIterationOptions vo;
  vo.tolerance = kSolverTolerance;
  const engine::Reward reward = engine::LinearReward(mdp, true_weights);
  const engine::ValueIterationResult opt = engine::SolveValueIteration(mdp, reward, vo);
  if (!opt.converged) return Error{"value iteration under the true weights did not converge"};
  auto mu_opt = Mu(mdp, opt.greedy);
  if (!mu_opt.ok()) return Error{"evaluating the optimal policy: " + mu_opt.error().message};
  m.has_truth = true;
  m.mu_optimal = scale * *mu_opt;
  m.value_expert = true_weights.dot(m.mu_optimal);
  m.value_learned = true_weights.dot(mu_mix);
  m.value_difference = m.value_expert - m.value_learned;

  // agreement: the probability that the learned behaviour (a component drawn by λ, then its
  // action drawn from π_j(·|s)) takes an action that is optimal under w* within τ, at a state
  // drawn from the expert's normalised discounted visitation; terminal states (nothing to
  // choose) are left out
  auto visitation = Occupancy(mdp, opt.greedy);
  if (!visitation.ok()) return Error{"the expert's state visitation: " + visitation.error().message};
  const double tau = std::max(kMinQTolerance, 4.0 * opt.error_bound);
  double mass = 0.0, agree = 0.0;
  for (int s = 0; s < S; ++s) {
    const double d = (*visitation)[s];
    if (d <= 0.0 || mdp.IsTerminal(s)) continue;
    const double best = opt.q.row(s).maxCoeff();
    double p_optimal = 0.0;
    for (size_t j = 0; j < n; ++j) {
      const double lambda = learned.lambda[static_cast<Eigen::Index>(j)];
      if (lambda == 0.0) continue;
      const engine::Policy& pi = *learned.policies[j];
      for (int a = 0; a < A; ++a)
        if (opt.q(s, a) >= best - tau) p_optimal += lambda * pi.Probability(s, a);
    }
    mass += d;
    agree += d * std::min(1.0, p_optimal);
  }
  // the expert never leaves a terminal start: nothing to disagree on
  m.policy_agreement = mass > 0.0 ? agree / mass : 1.0;
  return m;
}

}  // namespace apprentice::learners
