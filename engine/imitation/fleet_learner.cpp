// The fleet's shared learner and ThriftyDAgger's gate over it (fleet_internal.h).

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/imitation/fleet_internal.h"

namespace apprentice::imitation {

namespace {

QRiskOptions QOptions(const FleetOptions& o) {
  QRiskOptions q;
  q.steps = o.q_steps;
  q.seed = o.seed + 101;
  return q;
}

int ActionSize(const ActionSpace& s) { return s.Discrete() ? s.discrete : s.Dimensions(); }

}  // namespace

FleetLearner::FleetLearner(const FleetOptions& options, const Environment& prototype, Dataset demonstrations,
                           std::vector<QTransition> demonstration_transitions)
    : options_(options),
      evaluation_env_(prototype.Clone()),
      data_(std::move(demonstrations)),
      q_data_(std::move(demonstration_transitions)),
      q_(static_cast<int>(prototype.ObservationNames().size()), ActionSize(prototype.Actions()), QOptions(options)) {}

bool FleetLearner::UsesQ() const { return options_.q_learning && options_.condition == FleetCondition::kRobotGated; }

double FleetLearner::Q(const Eigen::VectorXd& o, const Action& a) const {
  if (!UsesQ() || !q_.Trained()) return 1.0;
  return q_.Value(o, ActionVector(a, data_.actions));
}

Status FleetLearner::Fit(int tick) {
  const bool first = !policy_;
  PolicySpec spec = options_.policy;
  spec.members = std::max(spec.members, 2);
  Result<std::unique_ptr<EnsemblePolicy>> made =
      MakeEnsemble(spec, data_.actions, static_cast<int>(data_.observation_names.size()));
  if (!made) return Error{"fleet: the policy: " + made.error().message};
  Dataset train = data_;
  Dataset held_out;
  if (first && data_.size() >= 20) {  // δ_h from held-out novelty (the authors' 10 %)
    train.samples.clear();
    for (int k = 0; k < data_.size(); ++k) (k % 10 == 9 ? held_out : train).samples.push_back(data_.samples[static_cast<size_t>(k)]);
  }
  FitOptions fo;
  fo.seed = options_.seed + 31 * static_cast<uint64_t>(fits_.size());
  Result<FitReport> fit = (*made)->Fit(train, fo);
  if (!fit) return Error{"fleet: fitting the policy on " + std::to_string(train.size()) + " samples: " + fit.error().message};
  policy_ = std::move(*made);
  fitted_size_ = data_.size();
  if (first) {
    double sum = 0.0;
    for (const Sample& s : train.samples) sum += ActionDistanceSquared(policy_->Act(s.observation), s.action, data_.actions);
    // floored as in gated_learners.cpp: an exact fit (k = 1) would never hand back otherwise
    thresholds_.delta_r = std::max(train.empty() ? 0.0 : sum / train.size(), 1e-6);
    std::vector<double> novelty;
    for (const Sample& s : held_out.empty() ? train.samples : held_out.samples) novelty.push_back(Novelty(s.observation));
    thresholds_.delta_h = ThriftyQuantile(novelty, 1.0 - options_.target_rate);
  }
  // Q_G serves only the robot-gated condition's gate (a human-gated fleet never reads it)
  const bool keep_q = options_.q_refit_steps == 0 && q_.Trained();  // Q_G kept as first fitted
  if (UsesQ() && !q_data_.empty() && !keep_q) {
    // Q_G's schedule: from scratch (q_steps) at the first fit, then warm-started refits of
    // q_refit_steps on the grown data set and the new policy's a_R(o′); a fleet refits after most
    // episodes, so a from-scratch Q_G each time was most of a session's cost
    const bool warm = options_.q_refit_steps >= 0 && q_.Trained();
    if (!warm) q_.Reset();
    q_.SetSteps(warm ? options_.q_refit_steps : options_.q_steps);
    const EnsemblePolicy* pi = policy_.get();
    const ActionSpace& space = data_.actions;
    Result<double> loss = q_.Train(q_data_, [pi, &space](const Eigen::VectorXd& o) { return ActionVector(pi->Act(o), space); });
    if (!loss) return Error{"fleet: Q_G: " + loss.error().message};
  }
  // the learner's progress: autonomous roll-outs (no gate, nobody helping) on fixed seeds
  int successes = 0;
  for (int k = 0; k < options_.evaluation_episodes; ++k) {
    Environment& env = *evaluation_env_;
    env.Reset(options_.seed * 7919 + 1000003 + static_cast<uint64_t>(k));
    for (int t = 0; t < env.MaxSteps(); ++t) {
      const StepOutcome out = env.Step(policy_->Act(env.Observe()));
      if (out.done) {
        successes += out.success ? 1 : 0;
        break;
      }
    }
  }
  // the window's values were measured with the previous model: measure them again
  for (Logged& l : window_) l.novelty = Novelty(l.observation), l.q = Q(l.observation, l.action);
  if (!first) UpdateThresholds();
  fits_.push_back({tick, fitted_size_,
                   options_.evaluation_episodes > 0 ? static_cast<double>(successes) / options_.evaluation_episodes : 0.0});
  return Status::Ok();
}

void FleetLearner::LogAutonomous(const Eigen::VectorXd& o, const Action& a, double novelty, double q) {
  Logged entry{o, a, novelty, q};
  if (window_.size() < kThresholdWindow) {
    window_.push_back(std::move(entry));
  } else {
    window_[window_next_] = std::move(entry);
    window_next_ = (window_next_ + 1) % kThresholdWindow;
  }
}

void FleetLearner::UpdateThresholds() {
  if (window_.size() <= 25) return;
  std::vector<double> novelty, q;
  for (const Logged& l : window_) novelty.push_back(l.novelty), q.push_back(l.q);
  thresholds_.delta_h = ThriftyQuantile(novelty, 1.0 - options_.target_rate);
  if (UsesQ() && q_.Trained()) {
    thresholds_.beta_h = ThriftyQuantile(q, options_.target_rate);
    thresholds_.beta_r = ThriftyQuantile(q, 0.5);
  }
}

Reason ThriftyFleetGate::Check(int robot, const Eigen::VectorXd& o, const Action& a_r) {
  const double novelty = learner_->Novelty(o);
  const double q = learner_->Q(o, a_r);
  learner_->LogAutonomous(o, a_r, novelty, q);
  // an infinite discrepancy: the switching step itself never hands back (the person acts first)
  const SwitchOutput out =
      switches_[static_cast<size_t>(robot)].Step({novelty, q, std::numeric_limits<double>::infinity()}, learner_->thresholds());
  return out.switched_to_human ? out.reason : Reason::kNone;
}

bool ThriftyFleetGate::HandBack(int robot, const Eigen::VectorXd& o, const Action& a_r, const Action& a_h) {
  const SwitchInput in{learner_->Novelty(o), learner_->Q(o, a_r), ActionDistanceSquared(a_r, a_h, learner_->data().actions)};
  return switches_[static_cast<size_t>(robot)].Step(in, learner_->thresholds()).switched_to_robot;
}

}  // namespace apprentice::imitation
