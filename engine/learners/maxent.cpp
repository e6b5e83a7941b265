#include "engine/learners/maxent.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "engine/assert.h"
#include "engine/linear_solve.h"
#include "engine/numeric.h"
#include "engine/solvers.h"
#include "engine/visitation.h"

namespace apprentice::learners {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// log Σ_j p_j exp(z_j) over the successors of s under action a; −∞ when no mass
double LogExpectExp(const engine::Transitions& t, engine::StateId s, int a, const Eigen::VectorXd& z) {
  const auto succ = t.Successors(s);
  const int n = static_cast<int>(succ.size());
  const double* p = t.Block(s) + a * n;
  double m = kNegInf;
  for (int j = 0; j < n; ++j)
    if (p[j] > 0.0) m = std::max(m, z[succ[j]]);
  if (!std::isfinite(m)) return kNegInf;
  double acc = 0.0;
  for (int j = 0; j < n; ++j)
    if (p[j] > 0.0) acc += p[j] * std::exp(z[succ[j]] - m);
  return m + std::log(acc);
}

// the discounted occupancy d = Σ_t γ^t D_t of `policy` from `start`: (I − γP_πᵀ) d = start by
// BiCGSTAB to a relative residual of 1e-13 (the TabularPlanner's occupancy solve), not the sparse
// LU of engine::DiscountedStateVisitation, which fills in and takes minutes on large MDPs (the
// highway's 29,376 states); SolveSparse falls back to LU when BiCGSTAB fails
Result<Eigen::VectorXd> Occupancy(const engine::TabularMdp& mdp, const engine::Policy& policy,
                                  const Eigen::VectorXd& start) {
  return engine::SolveSparse(engine::PolicySystem(mdp, policy), start, Eigen::VectorXd(), 1e-13, /*transpose=*/true);
}

// log Σ_j p_j exp(z_j) for every action of s at once, from ez = exp(z − shift) computed once per
// pass step (one exp per state instead of one per transition); falls back to the per-action
// maximum (LogExpectExp) when the shifted sum is too small to be exact (|z| spread > ~575), so the
// result is LogExpectExp's up to round-off
void LogExpectExpAll(const engine::Transitions& t, engine::StateId s, int actions, const Eigen::VectorXd& z,
                     const Eigen::VectorXd& ez, double shift, double* out) {
  const auto succ = t.Successors(s);
  const int n = static_cast<int>(succ.size());
  const double* block = t.Block(s);
  for (int a = 0; a < actions; ++a) {
    const double* p = block + a * n;
    double acc = 0.0;
    for (int j = 0; j < n; ++j) acc += p[j] * ez[succ[j]];
    out[a] = acc > 1e-250 ? shift + std::log(acc) : LogExpectExp(t, s, a, z);
  }
}

// ez = exp(z − max z) (−∞ entries give 0) and the shift
double ShiftedExp(const Eigen::VectorXd& z, Eigen::VectorXd& ez) {
  double shift = z.maxCoeff();
  if (!std::isfinite(shift)) shift = 0.0;
  ez = (z.array() - shift).exp().matrix();
  return shift;
}

struct SoftSolution {
  Eigen::VectorXd values;
  engine::Policy policy;
  int sweeps = 0;
  double residual = 0.0;
};

// Q(s, ·) from V for every state (terminal rows: r(s))
void AllSoftQ(const engine::TabularMdp& mdp, const engine::Reward& r, const Eigen::VectorXd& v,
              engine::PolicyTable& q) {
  const int S = mdp.num_states();
  const int A = mdp.num_actions();
  q.resize(S, A);
  for (engine::StateId s = 0; s < S; ++s) {
    if (mdp.IsTerminal(s)) {
      q.row(s).setConstant(r.state[s]);
      continue;
    }
    const auto succ = mdp.transitions.Successors(s);
    const int n = static_cast<int>(succ.size());
    const double* block = mdp.transitions.Block(s);
    for (int a = 0; a < A; ++a) {
      double acc = 0.0;
      for (int j = 0; j < n; ++j) acc += block[a * n + j] * v[succ[j]];
      q(s, a) = r.At(s, a, A) + mdp.gamma * acc;
    }
  }
}

// soft policy iteration (see SoftSolver::kPolicyIteration)
Result<SoftSolution> SoftPolicyIteration(const engine::TabularMdp& mdp, const engine::Reward& r,
                                         const Eigen::VectorXd& warm, double tolerance,
                                         const std::stop_token& stop) {
  const int S = mdp.num_states();
  const int A = mdp.num_actions();
  Eigen::VectorXd v = warm.size() == S ? warm : Eigen::VectorXd::Zero(S);
  for (engine::StateId s = 0; s < S; ++s)
    if (mdp.IsTerminal(s)) v[s] = r.state[s];
  engine::PolicyTable q;
  AllSoftQ(mdp, r, v, q);
  engine::Policy pi = engine::Policy::Stochastic(engine::SoftmaxRows(q));
  Eigen::VectorXd b(S);
  SoftSolution out;
  double last_residual = std::numeric_limits<double>::infinity();
  for (int iter = 0; iter < 200; ++iter) {
    if (stop.stop_requested()) return Error{"cancelled"};
    for (engine::StateId s = 0; s < S; ++s) {
      if (mdp.IsTerminal(s)) {
        b[s] = r.state[s];
        continue;
      }
      double acc = 0.0;
      for (int a = 0; a < A; ++a) {
        const double p = pi.Probability(s, a);
        if (p > 0.0) acc += p * (r.At(s, a, A) - std::log(p));
      }
      b[s] = acc;
    }
    // inexact Newton: solve only as accurately as the last residual asks (relative
    // 0.1·residual/(1 + ‖V‖∞), within [1e-15, 1e-3]); the stopping test below checks the V the
    // solve returned, so looseness costs rounds, never correctness
    const double rel = std::clamp(0.1 * std::min(last_residual, 1.0) / (1.0 + v.cwiseAbs().maxCoeff()), 1e-15, 1e-3);
    Result<Eigen::VectorXd> sol = engine::SolveSparse(engine::PolicySystem(mdp, pi), b, v, rel);
    if (!sol) return sol.error();
    v = std::move(*sol);
    ++out.sweeps;
    AllSoftQ(mdp, r, v, q);
    double residual = 0.0;
    for (engine::StateId s = 0; s < S; ++s)
      if (!mdp.IsTerminal(s)) residual = std::max(residual, std::abs(engine::LogSumExp(q.row(s).data(), A) - v[s]));
    if (!std::isfinite(residual)) return Error{"soft policy iteration: the values are not finite"};
    pi = engine::Policy::Stochastic(engine::SoftmaxRows(q));
    out.residual = residual;
    last_residual = residual;
    if (residual < tolerance) {
      out.values = std::move(v);
      out.policy = std::move(pi);
      return out;
    }
  }
  return Error{"soft policy iteration did not converge in 200 evaluations"};
}

}  // namespace

Result<std::unique_ptr<MaxEntLearner>> MaxEntLearner::Create(const engine::TabularMdp& mdp,
                                                             std::vector<engine::Trajectory> demos,
                                                             MaxEntOptions options) {
  if (demos.empty()) return Error{"no demonstrations"};
  if (Status st = engine::ValidateTrajectories(mdp, demos); !st) return st.error();
  for (size_t i = 0; i < demos.size(); ++i)
    if (demos[i].states.empty()) return Error{"demonstration " + std::to_string(i) + " is empty"};
  if (mdp.num_features() == 0) return Error{"the task has no features"};
  if (!(options.learning_rate > 0.0) || !std::isfinite(options.learning_rate))
    return Error{"the learning rate must be a positive number"};
  if (!(options.gradient_tolerance > 0.0)) return Error{"the gradient tolerance (epsilon) must be > 0"};
  if (options.max_iterations <= 0) return Error{"the iteration budget must be at least 1"};
  if (options.initial_weights.size() && (options.initial_weights.size() != mdp.num_features() ||
                                         !options.initial_weights.allFinite()))
    return Error{"the initial weights must be finite, one per feature"};
  if (options.variant == MaxEntVariant::kMaxEnt && mdp.HasStateActionFeatures())
    return Error{"MaxEnt (2008) uses state features only; use the causal variant"};
  if (options.variant == MaxEntVariant::kMaxCausalEnt && !(mdp.gamma < 1.0))
    return Error{"max causal entropy IRL (discounted) needs gamma < 1"};
  if (options.horizon < 0 || options.visitation_horizon < 0) return Error{"horizons must be >= 0"};
  auto learner = std::unique_ptr<MaxEntLearner>(new MaxEntLearner(mdp, std::move(demos), options));
  if (learner->mu_demo_.cwiseAbs().maxCoeff() == 0.0)
    return Error{"the demonstrations' feature counts are all zero (no feature is ever on)"};
  if (options.variant == MaxEntVariant::kMaxEnt && options.require_terminal) {
    for (size_t i = 0; i < learner->demos_.size(); ++i) {
      const auto& st = learner->demos_[i].states;
      if (!mdp.IsTerminal(st[std::min<size_t>(st.size(), learner->horizon_) - 1]))
        return Error{"demonstration " + std::to_string(i) + " does not reach a terminal (goal) state within " +
                     std::to_string(learner->horizon_) + " states"};
    }
    Result<MaxEntPass> pass = learner->Pass(learner->theta_, {}, {});
    if (!pass) return pass.error();
    for (engine::StateId s = 0; s < mdp.num_states(); ++s)
      if (learner->start_[s] > 0.0 && !std::isfinite(pass->log_partition[s]))
        return Error{"the goal is unreachable within " + std::to_string(learner->horizon_) +
                     " states from start state " + std::to_string(s)};
  }
  return learner;
}

MaxEntLearner::MaxEntLearner(const engine::TabularMdp& mdp, std::vector<engine::Trajectory> demos,
                             MaxEntOptions options)
    : mdp_(mdp), demos_(std::move(demos)), options_(std::move(options)) {
  const int k = mdp_.num_features();
  const int S = mdp_.num_states();
  const int A = mdp_.num_actions();
  size_t longest = 0;
  for (const auto& d : demos_) longest = std::max(longest, d.states.size());
  horizon_ = options_.horizon > 0 ? options_.horizon : static_cast<int>(longest);
  // μ_D with the learner's weighting of step t
  const bool causal = options_.variant == MaxEntVariant::kMaxCausalEnt;
  const bool discounted = causal && options_.visitation_horizon == 0;
  const size_t cap = causal ? (discounted ? SIZE_MAX : static_cast<size_t>(options_.visitation_horizon))
                            : static_cast<size_t>(horizon_);
  mu_demo_ = Eigen::VectorXd::Zero(k);
  start_ = Eigen::VectorXd::Zero(S);
  for (const auto& d : demos_) {
    start_[d.states[0]] += 1.0;
    double weight = discounted ? 1.0 - mdp_.gamma : 1.0;
    for (size_t t = 0; t < d.states.size() && t < cap; ++t) {
      const engine::StateId s = d.states[t];
      for (engine::FeatureMatrix::InnerIterator it(mdp_.state_features, s); it; ++it)
        mu_demo_[it.col()] += weight * it.value();
      if (mdp_.HasStateActionFeatures() && t < d.actions.size())
        for (engine::FeatureMatrix::InnerIterator it(mdp_.state_action_features, int64_t{s} * A + d.actions[t]); it; ++it)
          mu_demo_[it.col()] += weight * it.value();
      if (discounted) weight *= mdp_.gamma;
    }
  }
  mu_demo_ /= static_cast<double>(demos_.size());
  start_ /= static_cast<double>(demos_.size());
  theta_ = options_.initial_weights.size() ? options_.initial_weights : Eigen::VectorXd::Zero(k);
  adam_m_ = adam_v_ = Eigen::VectorXd::Zero(k);
}

std::string MaxEntLearner::Name() const {
  return options_.variant == MaxEntVariant::kMaxEnt ? "maxent" : "maxcausalent";
}

Result<MaxEntPass> MaxEntLearner::Pass(const Eigen::VectorXd& theta, const Eigen::VectorXd& warm,
                                       std::stop_token stop) const {
  const auto t0 = std::chrono::steady_clock::now();
  const int S = mdp_.num_states();
  const int A = mdp_.num_actions();
  const engine::Reward reward = engine::LinearReward(mdp_, theta);
  MaxEntPass out;
  if (options_.variant == MaxEntVariant::kMaxCausalEnt) {
    engine::ValueIterationOptions o;
    o.tolerance = options_.soft_vi_tolerance;
    o.stop = stop;
    if (warm.size() == S) o.initial_values = warm;
    SoftSolution soft;
    if (options_.soft_solver == SoftSolver::kPolicyIteration) {
      Result<SoftSolution> spi = SoftPolicyIteration(mdp_, reward, warm, options_.soft_vi_tolerance, stop);
      if (!spi) return spi.error();
      soft = std::move(*spi);
    } else {
      engine::SoftValueIterationResult svi = engine::SolveSoftValueIteration(mdp_, reward, o);
      if (svi.cancelled) return Error{"cancelled"};
      if (!svi.converged) return Error{"soft value iteration did not converge (NaN reward?)"};
      soft.values = std::move(svi.values);
      soft.policy = std::move(svi.policy);
      soft.sweeps = svi.sweeps;
      soft.residual = svi.residual;
    }
    out.stats.sweeps = soft.sweeps;
    out.stats.residual = soft.residual;
    out.stats.converged = true;
    out.values = soft.values;
    out.log_partition = soft.values;
    if (options_.visitation_horizon > 0) {
      // Σ_{t<L} D_t with D_{t+1} = P_πᵀ D_t (terminal rows of P_π are empty), as sparse products
      const Eigen::SparseMatrix<double, Eigen::RowMajor> p = engine::PolicyTransitions(mdp_, soft.policy);
      Eigen::VectorXd dt = start_;
      out.visitation = Eigen::VectorXd::Zero(S);
      for (int t = 0; t < options_.visitation_horizon; ++t) {
        out.visitation += dt;
        if (t + 1 < options_.visitation_horizon) dt = p.transpose() * dt;
      }
      out.expected = engine::FeatureExpectationsFromVisitation(mdp_, out.visitation, soft.policy);
    } else {
      Result<Eigen::VectorXd> d = Occupancy(mdp_, soft.policy, start_);
      if (!d) return d.error();
      out.visitation = *d;
      out.expected = engine::FeatureExpectationsFromVisitation(mdp_, *d, soft.policy) * (1.0 - mdp_.gamma);
    }
    out.policy.steps.push_back(std::move(soft.policy));
  } else {
    // Ziebart 2008 Algorithm 1 in log space (see maxent.h); zs[n] = logZ_n, n = 1..T
    const int T = horizon_;
    std::vector<Eigen::VectorXd> zs(T + 1, Eigen::VectorXd(S));
    for (engine::StateId s = 0; s < S; ++s)
      zs[1][s] = (options_.require_terminal && !mdp_.IsTerminal(s)) ? kNegInf : reward.state[s];
    out.policy.steps.resize(T);
    out.policy.steps[T - 1] = engine::Policy::Uniform(S, A);  // never used: no step after T−1
    engine::PolicyTable q(S, A);
    Eigen::VectorXd ez;
    std::vector<double> lee(A);
    for (int n = 2; n <= T; ++n) {
      if (stop.stop_requested()) return Error{"cancelled"};
      const Eigen::VectorXd& z = zs[n - 1];
      Eigen::VectorXd& next = zs[n];
      const double shift = ShiftedExp(z, ez);
      for (engine::StateId s = 0; s < S; ++s) {
        if (mdp_.IsTerminal(s)) {
          next[s] = reward.state[s];
          q.row(s).setZero();
          continue;
        }
        LogExpectExpAll(mdp_.transitions, s, A, z, ez, shift, lee.data());
        for (int a = 0; a < A; ++a) q(s, a) = reward.state[s] + lee[a];
        next[s] = engine::LogSumExp(q.row(s).data(), A);
      }
      out.policy.steps[T - n] = engine::Policy::Stochastic(engine::SoftmaxRows(q));
    }
    out.stats.sweeps = T - 1;
    out.stats.converged = true;
    out.log_partition = zs[T];
    // forward pass: D_{t+1}(s') = Σ_s Σ_a D_t(s) π_t(a|s) P(s'|s, a) Z_{n−1}(s') / Σ_s'' P Z_{n−1}(s''),
    // n = T − t: the successor weighted by what lies beyond it, as the path distribution implies.
    // On deterministic MDPs the weight is 1 and this is the paper's forward pass verbatim; with
    // stochastic transitions the paper's P(s'|s, a) alone would not be the gradient of log Z.
    Eigen::VectorXd d = start_, nd(S);
    out.visitation = Eigen::VectorXd::Zero(S);
    for (int t = 0; t < T; ++t) {
      out.visitation += d;
      if (t + 1 == T) break;
      const int n = T - t;
      const Eigen::VectorXd& z = zs[n - 1];
      const engine::Policy& pi = out.policy.steps[t];
      const double shift = ShiftedExp(z, ez);
      nd.setZero();
      for (engine::StateId s = 0; s < S; ++s) {
        if (d[s] == 0.0 || mdp_.IsTerminal(s)) continue;
        const auto succ = mdp_.transitions.Successors(s);
        const int m = static_cast<int>(succ.size());
        LogExpectExpAll(mdp_.transitions, s, A, z, ez, shift, lee.data());
        for (int a = 0; a < A; ++a) {
          const double w = d[s] * pi.Probability(s, a);
          if (w == 0.0) continue;
          const double base = lee[a];
          const double* p = mdp_.transitions.Block(s) + a * m;
          // exp(z − base) = ez·exp(shift − base) when ez is exact (the sum did not underflow)
          const double scale = shift - base < 700.0 ? std::exp(shift - base) : 0.0;
          for (int j = 0; j < m; ++j) {
            if (!(p[j] > 0.0)) continue;
            const double e = scale > 0.0 && ez[succ[j]] > 1e-250 ? ez[succ[j]] * scale : std::exp(z[succ[j]] - base);
            nd[succ[j]] += w * p[j] * e;
          }
        }
      }
      d.swap(nd);
    }
    out.expected = mdp_.state_features.transpose() * out.visitation;
  }
  out.stats.seconds = Since(t0);
  return out;
}

double MaxEntLearner::LogLikelihood(const Eigen::VectorXd& theta, const MaxEntPass& pass) const {
  const Eigen::VectorXd r = mdp_.state_features * theta;
  double total = 0.0;
  for (const auto& d : demos_) {
    if (options_.variant == MaxEntVariant::kMaxEnt) {
      const size_t L = std::min<size_t>(d.states.size(), horizon_);
      double ll = -pass.log_partition[d.states[0]];
      for (size_t t = 0; t < L; ++t) {
        ll += r[d.states[t]];
        if (t + 1 < L && t < d.actions.size()) {
          const engine::StateId s = d.states[t];
          const auto succ = mdp_.transitions.Successors(s);
          for (size_t j = 0; j < succ.size(); ++j)
            if (succ[j] == d.states[t + 1])
              ll += std::log(mdp_.transitions.Probability(s, d.actions[t], static_cast<int>(j)));
        }
      }
      total += ll;
    } else {
      const engine::Policy& pi = pass.policy.steps[0];
      for (size_t t = 0; t < d.actions.size() && t < d.states.size(); ++t)
        total += std::log(pi.Probability(d.states[t], d.actions[t]));
    }
  }
  return total / static_cast<double>(demos_.size());
}

Result<std::shared_ptr<const IterationRecord>> MaxEntLearner::Step(std::stop_token stop) {
  APPRENTICE_ASSERT(!done_);
  const auto t0 = std::chrono::steady_clock::now();
  Result<MaxEntPass> pass = Pass(theta_, warm_, stop);
  if (!pass) return pass.error();
  const Eigen::VectorXd grad = mu_demo_ - pass->expected;
  if (!grad.allFinite())
    return Error{"the gradient is not finite (the reward grew without bound; lower the learning rate)"};
  auto rec = std::make_shared<IterationRecord>();
  rec->iteration = static_cast<int>(history_.size());
  rec->weights = theta_;
  // the record's μ in the convention every learner's records, plots and CSVs share (the run's μ_E):
  // discounted, (1−γ)-scaled, from the demonstrations' starts. The causal variant's pass already
  // is; the 2008 variant's (and a finite visitation horizon's) counts are undiscounted, so its
  // policy is evaluated once more (docs/learners.md, "Units of μ").
  if (options_.variant == MaxEntVariant::kMaxCausalEnt && options_.visitation_horizon == 0) {
    rec->mu = pass->expected;
  } else {
    const engine::Policy& pi = pass->policy.steps[0];
    Result<Eigen::VectorXd> d = Occupancy(mdp_, pi, start_);
    if (!d) return d.error();
    rec->mu = engine::FeatureExpectationsFromVisitation(mdp_, *d, pi) * (1.0 - mdp_.gamma);
  }
  rec->objective_name = "grad_norm";
  rec->objective = grad.norm();
  rec->planner = pass->stats;
  const double ll = LogLikelihood(theta_, *pass);

  // one optimiser step (committed only once everything above succeeded)
  Eigen::VectorXd step;
  const int it = rec->iteration + 1;
  if (options_.optimizer == MaxEntOptimizer::kAdam) {
    Eigen::VectorXd m = 0.9 * adam_m_ + 0.1 * grad;
    Eigen::VectorXd v = 0.999 * adam_v_ + 0.001 * grad.cwiseAbs2();
    const Eigen::VectorXd m_hat = m / (1.0 - std::pow(0.9, it));
    const Eigen::VectorXd v_hat = v / (1.0 - std::pow(0.999, it));
    step = options_.learning_rate * m_hat.cwiseQuotient((v_hat.cwiseSqrt().array() + 1e-8).matrix());
    adam_m_ = m;
    adam_v_ = v;
  } else {
    step = options_.learning_rate * grad;
  }
  converged_ = rec->objective <= options_.gradient_tolerance;
  last_theta_ = theta_;
  last_mu_ = rec->mu;
  last_policy_ = std::make_shared<const engine::Policy>(pass->policy.steps[0]);
  if (options_.variant == MaxEntVariant::kMaxCausalEnt) warm_ = pass->values;
  if (!converged_) theta_ += step;
  rec->extras = {{"log_likelihood", ll}, {"step", converged_ ? 0.0 : step.norm()}};
  done_ = converged_ || it >= options_.max_iterations;
  rec->converged = converged_;
  rec->seconds = Since(t0);
  history_.push_back(rec);
  return std::shared_ptr<const IterationRecord>(rec);
}

LearnedResult MaxEntLearner::Learned() const {
  return SinglePolicyResult(last_theta_.size() ? last_theta_ : theta_, converged_, last_policy_, last_mu_);
}

}  // namespace apprentice::learners
