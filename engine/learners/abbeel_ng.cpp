#include "engine/learners/abbeel_ng.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/assert.h"
#include "engine/learners/min_norm_point.h"

namespace apprentice::learners {
namespace {

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Status CheckExpertFeatures(const Planner& planner, const Eigen::VectorXd& mu_expert) {
  if (planner.NumFeatures() == 0) return Error{"the task has no features"};
  if (mu_expert.size() != planner.NumFeatures())
    return Error{"the expert's feature expectations have " + std::to_string(mu_expert.size()) +
                 " entries, the task has " + std::to_string(planner.NumFeatures()) + " features"};
  if (!mu_expert.allFinite()) return Error{"the expert's feature expectations are not finite (NaN)"};
  if (mu_expert.cwiseAbs().maxCoeff() == 0.0)
    return Error{"the expert's feature expectations are all zero (no feature is ever on along "
                 "the demonstrations)"};
  return Status::Ok();
}

Result<Mixture> MixFeatureExpectations(const std::vector<Eigen::VectorXd>& mus,
                                       const Eigen::VectorXd& mu_expert) {
  if (mus.empty()) return Error{"mixing: no policies"};
  Eigen::MatrixXd diffs(mu_expert.size(), static_cast<Eigen::Index>(mus.size()));
  for (size_t j = 0; j < mus.size(); ++j) diffs.col(static_cast<Eigen::Index>(j)) = mu_expert - mus[j];
  Result<MinNormPointResult> mnp = MinNormPoint(diffs);
  if (!mnp) return mnp.error();
  Mixture m;
  m.lambda = mnp->weights;
  m.mu_mix = Eigen::VectorXd::Zero(mu_expert.size());
  for (size_t j = 0; j < mus.size(); ++j) m.mu_mix += m.lambda[static_cast<Eigen::Index>(j)] * mus[j];
  m.distance = (mu_expert - m.mu_mix).norm();
  return m;
}

Result<std::unique_ptr<AbbeelNgLearner>> AbbeelNgLearner::Create(Planner& planner,
                                                                 Eigen::VectorXd mu_expert,
                                                                 AbbeelNgOptions options) {
  if (Status st = CheckExpertFeatures(planner, mu_expert); !st) return st.error();
  if (!planner.Scaled())
    return Error{"Abbeel & Ng needs feature expectations scaled by (1 - gamma) (planner option)"};
  if (!(options.epsilon > 0.0) || !std::isfinite(options.epsilon))
    return Error{"epsilon must be a positive number (got " + std::to_string(options.epsilon) + ")"};
  if (options.max_iterations <= 0) return Error{"the iteration budget must be at least 1"};
  return std::unique_ptr<AbbeelNgLearner>(
      new AbbeelNgLearner(planner, std::move(mu_expert), options));
}

AbbeelNgLearner::AbbeelNgLearner(Planner& planner, Eigen::VectorXd mu_expert,
                                 AbbeelNgOptions options)
    : planner_(planner), mu_expert_(std::move(mu_expert)), options_(options) {}

std::string AbbeelNgLearner::Name() const {
  return options_.method == AbbeelNgMethod::kMaxMargin ? "max-margin" : "projection";
}

Result<std::shared_ptr<const IterationRecord>> AbbeelNgLearner::Step(std::stop_token stop) {
  APPRENTICE_ASSERT(!done_);
  const auto t0 = std::chrono::steady_clock::now();
  const int k = planner_.NumFeatures();
  auto rec = std::make_shared<IterationRecord>();
  rec->iteration = static_cast<int>(history_.size());
  rec->objective_name = "margin";

  if (policies_.empty()) {
    // iteration 0: a seeded random π(0) and μ(0)
    auto pi0 = std::make_shared<const engine::Policy>(planner_.RandomBehaviour(options_.seed));
    Result<Eigen::VectorXd> mu0 = planner_.Evaluate(*pi0);
    if (!mu0) return mu0.error();
    policies_.push_back(pi0);
    mus_.push_back(*mu0);
    mu_bar_ = *mu0;
    lambda_ = Eigen::VectorXd::Ones(1);
    rec->weights = Eigen::VectorXd::Zero(k);
    rec->mu = *mu0;
    rec->objective = (mu_expert_ - *mu0).norm();
    rec->mu_bar = mu_bar_;
    rec->lambda = lambda_;
    rec->extras = {{"mix_distance", rec->objective}};
    rec->seconds = Since(t0);
    history_.push_back(rec);
    return std::shared_ptr<const IterationRecord>(rec);
  }

  // w(i), t(i) from μ(0..i−1)
  const int i = static_cast<int>(policies_.size());
  Eigen::VectorXd w, mu_bar, lambda;
  double t = 0.0, c = -1.0;
  if (options_.method == AbbeelNgMethod::kMaxMargin) {
    // t(i) = max_{‖w‖₂≤1} min_j w·(μ_E − μ(j)) = ‖z*‖, z* = min-norm point of conv{μ_E − μ(j)}
    Result<Mixture> m = MixFeatureExpectations(mus_, mu_expert_);
    if (!m) return m.error();
    const Eigen::VectorXd z = mu_expert_ - m->mu_mix;
    t = z.norm();
    w = t > 0.0 ? Eigen::VectorXd(z / t) : Eigen::VectorXd(Eigen::VectorXd::Zero(k));
    mu_bar = m->mu_mix;
    lambda = m->lambda;
  } else {
    // §3.1: μ̄(i−1) = μ̄(i−2) + c (μ(i−1) − μ̄(i−2)), c = d·(μ_E − μ̄)/(d·d) (clamped to [0, 1]
    // unless clamp_step is off: then λ may leave the simplex, Σλ = 1 still)
    mu_bar = mu_bar_;
    lambda = lambda_;
    if (i >= 2) {
      const Eigen::VectorXd d = mus_.back() - mu_bar_;
      const double dd = d.squaredNorm();
      c = dd > 0.0 ? d.dot(mu_expert_ - mu_bar_) / dd : 0.0;
      if (options_.clamp_step) c = std::clamp(c, 0.0, 1.0);
      mu_bar = mu_bar_ + c * d;
      lambda = (1.0 - c) * lambda_;
      lambda.conservativeResize(i);
      lambda[i - 1] = c;
    }
    w = mu_expert_ - mu_bar;
    t = w.norm();
  }
  rec->weights = w;
  rec->objective = t;
  rec->mu_bar = mu_bar;
  rec->lambda = lambda;
  if (c >= 0.0) rec->extras.emplace_back("c", c);

  const bool stop_now = t <= options_.epsilon;
  if (!stop_now) {
    Result<BestResponse> br = planner_.Solve(w, stop);
    if (!br) return br.error();
    rec->mu = br->mu;
    rec->planner = br->stats;
    policies_.push_back(br->policy);
    mus_.push_back(br->mu);
  }
  // commit (nothing above changed the learner when the planner failed)
  if (options_.method == AbbeelNgMethod::kProjection) {
    mu_bar_ = mu_bar;
    lambda_ = lambda;
  }
  last_w_ = w;
  Result<Mixture> mix = MixFeatureExpectations(mus_, mu_expert_);
  if (!mix) return mix.error();
  rec->extras.emplace_back("mix_distance", mix->distance);
  converged_ = stop_now;
  done_ = stop_now || i >= options_.max_iterations;
  rec->converged = converged_;
  rec->seconds = Since(t0);
  history_.push_back(rec);
  return std::shared_ptr<const IterationRecord>(rec);
}

LearnedResult AbbeelNgLearner::Learned() const {
  LearnedResult out;
  out.weights = last_w_.size() ? last_w_ : Eigen::VectorXd::Zero(planner_.NumFeatures());
  out.policies = policies_;
  out.policy_mu = mus_;
  out.converged = converged_;
  if (mus_.empty()) return out;
  Result<Mixture> mix = MixFeatureExpectations(mus_, mu_expert_);
  if (mix) {
    out.lambda = mix->lambda;
    out.mu_mix = mix->mu_mix;
  }
  double best = INFINITY;
  for (size_t j = 0; j < mus_.size(); ++j) {
    const double dist = (mu_expert_ - mus_[j]).norm();
    if (dist < best) best = dist, out.closest_single = static_cast<int>(j);
  }
  return out;
}

}  // namespace apprentice::learners
