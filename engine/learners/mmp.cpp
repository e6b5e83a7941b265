#include "engine/learners/mmp.h"

#include <chrono>
#include <cmath>

#include "engine/assert.h"
#include "engine/learners/abbeel_ng.h"

namespace apprentice::learners {

Eigen::VectorXd OffPathLoss(int num_states, const std::vector<engine::Trajectory>& demos, double value) {
  Eigen::VectorXd loss = Eigen::VectorXd::Constant(num_states, value);
  for (const auto& d : demos)
    for (engine::StateId s : d.states)
      if (s >= 0 && s < num_states) loss[s] = 0.0;
  return loss;
}

Eigen::VectorXd DisagreementLoss(int num_states, int num_actions, const std::vector<engine::Trajectory>& demos,
                                 double value) {
  const int64_t A = num_actions;
  Eigen::VectorXd loss = Eigen::VectorXd::Zero(num_states * A);
  std::vector<char> observed(num_states, 0);
  for (const auto& d : demos)
    for (size_t t = 0; t < d.states.size() && t < d.actions.size(); ++t)
      if (d.states[t] >= 0 && d.states[t] < num_states) observed[d.states[t]] = 1;
  for (int s = 0; s < num_states; ++s)
    if (observed[s]) loss.segment(s * A, A).setConstant(value);
  for (const auto& d : demos)
    for (size_t t = 0; t < d.states.size() && t < d.actions.size(); ++t)
      if (d.states[t] >= 0 && d.states[t] < num_states && d.actions[t] >= 0 && d.actions[t] < num_actions)
        loss[d.states[t] * A + d.actions[t]] = 0.0;
  return loss;
}

Result<std::unique_ptr<MmpLearner>> MmpLearner::Create(std::vector<MmpWorld> worlds, MmpOptions options) {
  if (worlds.empty()) return Error{"MMP needs at least one training world"};
  const int k = worlds[0].planner ? worlds[0].planner->NumFeatures() : 0;
  for (size_t i = 0; i < worlds.size(); ++i) {
    const MmpWorld& w = worlds[i];
    const std::string name = "training world " + std::to_string(i) + ": ";
    if (!w.planner) return Error{name + "no planner"};
    if (w.planner->NumFeatures() != k) return Error{name + "its features differ from world 0's"};
    if (Status st = CheckExpertFeatures(*w.planner, w.mu_expert); !st) return Error{name + st.error().message};
    if (!w.state_loss.allFinite() || (w.state_loss.size() && w.state_loss.minCoeff() < 0.0))
      return Error{name + "the loss must be finite and non-negative"};
    if (!(w.beta > 0.0)) return Error{name + "beta must be > 0"};
  }
  if (!(options.regularization >= 0.0) || !std::isfinite(options.regularization))
    return Error{"the regularisation lambda must be >= 0"};
  if (!(options.rate > 0.0) || !std::isfinite(options.rate)) return Error{"the step size rate must be > 0"};
  if (options.max_iterations <= 0) return Error{"the iteration budget must be at least 1"};
  if (options.initial_weights.size() && (options.initial_weights.size() != k || !options.initial_weights.allFinite()))
    return Error{"the initial weights must be finite, one per feature"};
  return std::unique_ptr<MmpLearner>(new MmpLearner(std::move(worlds), std::move(options)));
}

MmpLearner::MmpLearner(std::vector<MmpWorld> worlds, MmpOptions options)
    : worlds_(std::move(worlds)), options_(std::move(options)) {
  const int k = worlds_[0].planner->NumFeatures();
  w_ = options_.initial_weights.size() ? options_.initial_weights : Eigen::VectorXd::Zero(k);
  if (options_.projection) w_ = options_.projection(w_);
}

Result<std::shared_ptr<const IterationRecord>> MmpLearner::Step(std::stop_token stop) {
  APPRENTICE_ASSERT(!done_);
  const auto t0 = std::chrono::steady_clock::now();
  const int k = static_cast<int>(w_.size());
  const double n = static_cast<double>(worlds_.size());
  Eigen::VectorXd g = options_.regularization * w_;
  Eigen::VectorXd mean_mu = Eigen::VectorXd::Zero(k);
  double hinge = 0.0;
  bool all_met = true;
  PlannerStats stats;
  for (const MmpWorld& world : worlds_) {
    Result<BestResponse> br = world.planner->SolveLossAugmented(w_, world.state_loss, stop);
    if (!br) return br.error();
    // ζ_i = max_π (w·μ + l·d) − w·μ_i ≥ 0 when μ_i is a feasible flow with zero loss
    const double zeta = w_.dot(br->mu) + br->loss - w_.dot(world.mu_expert);
    hinge += world.beta * zeta / n;
    if (zeta > 1e-9) all_met = false;
    g += world.beta * (br->mu - world.mu_expert) / n;
    mean_mu += br->mu / n;
    stats.sweeps += br->stats.sweeps;
    stats.residual = std::max(stats.residual, br->stats.residual);
    stats.seconds += br->stats.seconds;
  }
  stats.converged = true;
  if (!g.allFinite()) return Error{"the subgradient is not finite"};
  const int t = static_cast<int>(history_.size()) + 1;
  const double alpha = options_.rate / std::sqrt(static_cast<double>(t));
  const double objective = hinge + 0.5 * options_.regularization * w_.squaredNorm();

  auto rec = std::make_shared<IterationRecord>();
  rec->iteration = t - 1;
  rec->weights = w_;
  rec->mu = mean_mu;
  rec->objective_name = "objective";
  rec->objective = objective;
  rec->extras = {{"hinge", hinge}, {"alpha", alpha}, {"grad_norm", g.norm()}, {"margins_met", all_met ? 1.0 : 0.0}};
  rec->planner = stats;

  const bool best = best_w_.size() == 0 || objective < best_objective_;
  const bool finishing = t >= options_.max_iterations;
  if (best || (finishing && !best_policy_)) {
    // the behaviour under the best w: world 0's plain (not loss-augmented) plan
    Result<BestResponse> plain = worlds_[0].planner->Solve(best ? w_ : best_w_, stop);
    if (!plain) return plain.error();
    best_policy_ = plain->policy;
    best_mu_ = plain->mu;
  }
  if (best) {
    best_w_ = w_;
    best_objective_ = objective;
    margins_met_ = all_met;
  }
  if (options_.per_feature_steps) {
    if (g_squared_.size() != g.size()) g_squared_ = Eigen::VectorXd::Zero(g.size());
    g_squared_ += g.cwiseAbs2();
    w_ -= options_.rate * g.cwiseQuotient((g_squared_.array() + 1e-12).sqrt().matrix());
  } else {
    w_ -= alpha * g;
  }
  if (options_.projection) w_ = options_.projection(w_);
  done_ = finishing;
  rec->converged = all_met;
  rec->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  history_.push_back(rec);
  return std::shared_ptr<const IterationRecord>(rec);
}

LearnedResult MmpLearner::Learned() const {
  return SinglePolicyResult(best_w_.size() ? best_w_ : w_, margins_met_, best_policy_, best_mu_);
}

}  // namespace apprentice::learners
