#include "engine/learners/mwal.h"

#include <chrono>
#include <cmath>

#include "engine/assert.h"
#include "engine/learners/abbeel_ng.h"

namespace apprentice::learners {

Result<std::unique_ptr<MwalLearner>> MwalLearner::Create(Planner& planner, Eigen::VectorXd mu_expert,
                                                         MwalOptions options) {
  if (Status st = CheckExpertFeatures(planner, mu_expert); !st) return st.error();
  if (!planner.Scaled()) return Error{"MWAL needs feature expectations scaled by (1 - gamma)"};
  if (options.iterations <= 0) return Error{"the iteration budget T must be at least 1"};
  if (planner.NumFeatures() < 2) return Error{"MWAL needs at least two features"};
  if (mu_expert.minCoeff() < 0.0 || mu_expert.maxCoeff() > 1.0 + 1e-9)
    return Error{"MWAL needs features in [0, 1] (scaled expert feature expectations outside [0, 1])"};
  return std::unique_ptr<MwalLearner>(new MwalLearner(planner, std::move(mu_expert), options));
}

MwalLearner::MwalLearner(Planner& planner, Eigen::VectorXd mu_expert, MwalOptions options)
    : planner_(planner), mu_expert_(std::move(mu_expert)), options_(options) {
  const double k = static_cast<double>(mu_expert_.size());
  beta_ = 1.0 / (1.0 + std::sqrt(2.0 * std::log(k) / options_.iterations));
  log_w_ = Eigen::VectorXd::Zero(mu_expert_.size());
  mu_sum_ = Eigen::VectorXd::Zero(mu_expert_.size());
}

Result<std::shared_ptr<const IterationRecord>> MwalLearner::Step(std::stop_token stop) {
  APPRENTICE_ASSERT(!Done());
  const auto t0 = std::chrono::steady_clock::now();
  // w = W / ΣW from log W, max-shifted
  Eigen::VectorXd w = (log_w_.array() - log_w_.maxCoeff()).exp().matrix();
  w /= w.sum();
  Result<BestResponse> br = planner_.Solve(w, stop);
  if (!br) return br.error();
  const Eigen::VectorXd g = ((br->mu - mu_expert_).array() + 2.0).matrix() / 4.0;
  log_w_ += std::log(beta_) * g;
  policies_.push_back(br->policy);
  mus_.push_back(br->mu);
  mu_sum_ += br->mu;
  last_w_ = w;
  const int t = static_cast<int>(policies_.size());

  auto rec = std::make_shared<IterationRecord>();
  rec->iteration = t - 1;
  rec->weights = w;
  rec->mu = br->mu;
  rec->objective_name = "min_gap";
  rec->objective = (mu_sum_ / t - mu_expert_).minCoeff();
  rec->extras = {{"wG", w.dot(g)}, {"beta", beta_}};
  rec->lambda = Eigen::VectorXd::Constant(t, 1.0 / t);
  rec->mu_bar = mu_sum_ / t;
  rec->planner = br->stats;
  rec->converged = Done();
  rec->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  history_.push_back(rec);
  return std::shared_ptr<const IterationRecord>(rec);
}

LearnedResult MwalLearner::Learned() const {
  LearnedResult out;
  out.weights = last_w_.size() ? last_w_ : Eigen::VectorXd::Constant(mu_expert_.size(), 1.0 / mu_expert_.size());
  out.policies = policies_;
  out.policy_mu = mus_;
  out.converged = Done();
  if (policies_.empty()) return out;
  const int t = static_cast<int>(policies_.size());
  out.lambda = Eigen::VectorXd::Constant(t, 1.0 / t);
  out.mu_mix = mu_sum_ / t;
  double best = INFINITY;
  for (int j = 0; j < t; ++j) {
    const double d = (mu_expert_ - mus_[static_cast<size_t>(j)]).norm();
    if (d < best) best = d, out.closest_single = j;
  }
  return out;
}

}  // namespace apprentice::learners
