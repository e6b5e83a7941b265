// Each variant's gate (dagger_family.h): behavioural cloning, DAgger's β mixture, HG-DAgger's
// person gate, EnsembleDAgger's and SafeDAgger's robot gates, ThriftyDAgger's novelty and risk
// switch. The rules themselves are gating.h's; the citations are there and in
// dagger_family.h.

#include <cmath>

#include "engine/imitation/dagger_family_internal.h"
#include "engine/imitation/gating.h"
#include "engine/imitation/q_risk.h"

namespace apprentice::imitation::detail {

namespace {

// ---- bc: Pomerleau 1989; no roll-outs of its own ----
class Bc final : public InteractiveLearner {
 public:
  using InteractiveLearner::InteractiveLearner;

 protected:
  Result<GateDecision> Decide(StepState&) override { return GateDecision{}; }
};

// ---- dagger: Ross, Gordon & Bagnell 2011 ----
class Dagger final : public InteractiveLearner {
 public:
  using InteractiveLearner::InteractiveLearner;

 protected:
  void BeginIteration(int i) override {
    // β_1 = 1; then I(i = 1) (their experiments) or p^{i−1}
    beta_ = i == 1 ? 1.0 : options().beta_exponential ? std::pow(options().beta_p, i - 1) : 0.0;
  }
  Result<GateDecision> Decide(StepState& s) override {
    GateDecision d;
    d.record = true;  // every visited state, labelled by the expert
    // π_i = β_iπ* + (1 − β_i)π̂_i, the mixture drawn per step [derived, ALGORITHMS.md §8]
    const bool expert = !s.robot || rng().Uniform() < beta_;
    d.actor = expert ? Actor::kExpert : Actor::kRobot;
    d.reason = expert ? Reason::kMixture : Reason::kNone;
    return d;
  }
};

// ---- hg-dagger: Kelly et al. 2019 ----
class HgDagger final : public InteractiveLearner {
 public:
  using InteractiveLearner::InteractiveLearner;

 protected:
  Result<GateDecision> Decide(StepState& s) override {
    GateDecision d;
    const double doubt = ensemble() ? ensemble()->Doubt(s.observation) : kNoValue;
    d.novelty = doubt;
    d.novelty_threshold = tau_;
    if (problem().person->WantsControl(*s.env)) {
      d.actor = Actor::kPerson;
      d.reason = Reason::kPersonTookOver;
      d.record = true;  // only intervention segments join D
      if (s.previous == Actor::kRobot && !std::isnan(doubt)) {
        doubts_.push_back(doubt);  // ξ logged at each takeover
        tau_ = HgDaggerTau(doubts_);
      }
    }
    return d;
  }
  void AddExtras(learners::IterationRecord& r) const override {
    r.extras.push_back({"tau", tau_});
    r.extras.push_back({"takeovers_logged", static_cast<double>(doubts_.size())});
  }

 private:
  std::vector<double> doubts_;
  double tau_ = kNoValue;
};

// ---- ensemble-dagger: Menda et al. 2018 ----
class EnsembleDagger final : public InteractiveLearner {
 public:
  using InteractiveLearner::InteractiveLearner;

 protected:
  Result<GateDecision> Decide(StepState& s) override {
    GateDecision d;
    d.record = true;  // the expert labels every visited state
    Result<Action> expert = s.ExpertAction();
    if (!expert) return Error{"ensemble-dagger: the expert: " + expert.error().message};
    if (!s.robot) {
      d.actor = Actor::kExpert, d.reason = Reason::kDemonstration;
      return d;
    }
    const double distance = std::sqrt(ActionDistanceSquared(*s.robot, *expert, s.env->Actions()));
    const double doubt = ensemble() ? ensemble()->Doubt(s.observation) : 0.0;
    d.novelty = doubt;
    d.novelty_threshold = options().chi;
    d.discrepancy = distance * distance;
    if (!EnsembleNoviceActs(distance, doubt, options().tau, options().chi)) {
      d.help = true;
      d.reason = distance > options().tau ? Reason::kDiscrepancy : Reason::kNovel;
    }
    return d;
  }
  void AddExtras(learners::IterationRecord& r) const override {
    r.extras.push_back({"tau", options().tau});
    r.extras.push_back({"chi", options().chi});
  }
};

// ---- safe-dagger: Zhang & Cho 2016 ----
class SafeDagger final : public InteractiveLearner {
 public:
  using InteractiveLearner::InteractiveLearner;

 protected:
  Status AfterFit(bool, std::stop_token stop) override {
    // the safety classifier's data: D's observations, labelled 1[‖π(o) − π*(o)‖² > τ] with the
    // expert's (or person's) label as π*(o)
    const Dataset& data = aggregate();
    Dataset safety;
    safety.actions.discrete = 2;
    safety.actions.names = {"safe", "unsafe"};
    safety.observation_names = data.observation_names;
    int unsafe = 0;
    for (const Sample& s : data.samples) {
      const Action predicted = robot()->Act(s.observation);
      Sample t;
      t.observation = s.observation;
      t.action.index = SafeDaggerLabel(ActionDistanceSquared(predicted, s.action, data.actions), options().tau);
      t.acted = t.action;
      unsafe += t.action.index;
      safety.samples.push_back(std::move(t));
    }
    unsafe_fraction_ = data.empty() ? 0.0 : static_cast<double>(unsafe) / data.size();
    classifier_.reset();
    constant_unsafe_ = unsafe * 2 > data.size();
    if (unsafe == 0 || unsafe == data.size()) return Status::Ok();  // one class only: a constant
    PolicySpec spec;
    spec.kind = options().classifier;
    spec.epochs = problem().policy.epochs;
    Result<std::unique_ptr<Policy>> c = MakePolicy(spec, safety.actions, static_cast<int>(data.observation_names.size()));
    if (!c) return Error{"safe-dagger: the safety classifier: " + c.error().message};
    FitOptions fo;
    fo.seed = problem().seed + 17;
    fo.stop = stop;
    if (Result<FitReport> f = (*c)->Fit(safety, fo); !f) return Error{"safe-dagger: the safety classifier: " + f.error().message};
    classifier_ = std::move(*c);
    return Status::Ok();
  }
  Result<GateDecision> Decide(StepState& s) override {
    GateDecision d;
    const double p_unsafe = classifier_ ? classifier_->Output(s.observation)[1] : (constant_unsafe_ ? 1.0 : 0.0);
    d.risk = p_unsafe;
    d.risk_threshold = 0.5;
    if (!s.robot || p_unsafe > 0.5) {
      d.help = true;
      d.reason = Reason::kUnsafe;
      d.record = true;  // only the queried states join D
    }
    return d;
  }
  void AddExtras(learners::IterationRecord& r) const override {
    r.extras.push_back({"tau", options().tau});
    r.extras.push_back({"unsafe_fraction", unsafe_fraction_});
  }

 private:
  std::unique_ptr<Policy> classifier_;
  bool constant_unsafe_ = false;
  double unsafe_fraction_ = 0.0;
};

// ---- thrifty-dagger: Hoque et al. 2021 ----
class ThriftyDagger final : public InteractiveLearner {
 public:
  ThriftyDagger(Variant v, const ImitationOptions& o, ImitationProblem&& p)
      : InteractiveLearner(v, o, std::move(p)),
        q_(static_cast<int>(problem().environment->ObservationNames().size()),
           problem().environment->Actions().Discrete() ? problem().environment->Actions().discrete
                                                       : problem().environment->Actions().Dimensions(),
           QOptions(o, problem().seed)) {}

 protected:
  bool HoldsOutInitially() const override { return true; }

  Status AfterFit(bool initial, std::stop_token stop) override {
    const ActionSpace& space = problem().environment->Actions();
    if (initial) {
      // δ_r = mean training discrepancy; δ_h from the held-out novelty (the authors' code)
      const Dataset& data = aggregate();
      double sum = 0.0;
      int count = 0;
      for (const Sample& s : data.samples) {
        sum += ActionDistanceSquared(robot()->Act(s.observation), s.action, space);
        ++count;
      }
      t_.delta_r = count ? sum / count : 0.0;
      std::vector<double> novelty;
      for (const Sample& s : held_out().empty() ? data.samples : held_out()) novelty.push_back(Novelty(s.observation));
      t_.delta_h = ThriftyQuantile(novelty, 1.0 - options().target_rate);
      t_.beta_h = 0.48, t_.beta_r = 0.495;  // the authors' a-priori guesses
      // Q data from the demonstrations: consecutive samples of an episode; the last one reaches
      // the goal (ALGORITHMS.md §8: "demos (last step = success)")
      for (size_t k = 0; k < data.samples.size(); ++k) {
        const Sample& s = data.samples[k];
        const bool last = k + 1 == data.samples.size() || data.samples[k + 1].episode != s.episode;
        q_data_.push_back({s.observation, ActionVector(s.action, space),
                           last ? s.observation : data.samples[k + 1].observation, last ? 1.0 : 0.0, last});
      }
      // the authors' iteration 0: no roll-outs, Q trained on the offline data first
      return TrainQ(stop);
    }
    return Status::Ok();
  }

  Status TrainQ(std::stop_token stop) {
    if (!options().q_learning) return Status::Ok();
    q_.Reset();
    const ActionSpace& space = problem().environment->Actions();
    const Policy* pi = robot();
    Result<double> loss = q_.Train(q_data_, [pi, &space](const Eigen::VectorXd& o) { return ActionVector(pi->Act(o), space); },
                                   stop);
    if (!loss) return Error{"thrifty-dagger: " + loss.error().message};
    q_loss_ = *loss;
    return Status::Ok();
  }

  Status AfterEvaluation(const std::vector<EpisodeResult>& episodes, std::stop_token stop) override {
    // Q_risk is retrained after each policy fit, on every transition so far plus the autonomous
    // validation roll-outs (the authors' test_agent data); only when the variant learns Q
    if (!options().q_learning) return Status::Ok();
    for (const EpisodeResult& e : episodes) AddTransitions(e);
    return TrainQ(stop);
  }

  void BeginEpisode() override { switch_.Reset(); }
  void BeginIteration(int) override { novelty_log_.clear(), q_log_.clear(); }

  Result<GateDecision> Decide(StepState& s) override {
    GateDecision d;
    const ActionSpace& space = s.env->Actions();
    if (!s.robot) {
      d.help = true, d.reason = Reason::kNovel, d.record = true;
      return d;
    }
    const double novelty = Novelty(s.observation);
    const double q = options().q_learning && q_.Trained() ? q_.Value(s.observation, ActionVector(*s.robot, space)) : 1.0;
    SwitchInput in{novelty, q, 0.0};
    const bool robot_mode = !switch_.HumanInControl();
    if (robot_mode) novelty_log_.push_back(novelty), q_log_.push_back(q);
    // who would help, and their action (asked only when the human is, or becomes, in control):
    // the hand-back test needs a_H, the person's action when the person answers, else the expert's
    const auto helper_action = [&]() -> std::optional<Action> {
      if (s.PersonAnswers()) {
        std::optional<Action> a = s.PersonAction();
        if (a) return a;
      }
      if (Result<Action> e = s.ExpertAction(); e) return *e;
      return std::nullopt;
    };
    ThriftySwitch probe = switch_;
    SwitchOutput out = probe.Step(in, t_);
    if (out.human) {
      const std::optional<Action> a_h = helper_action();
      in.discrepancy = a_h ? ActionDistanceSquared(*s.robot, *a_h, space) : 0.0;
      out = switch_.Step(in, t_);
    } else {
      switch_ = probe;
    }
    d.novelty = novelty;
    d.novelty_threshold = t_.delta_h;
    d.risk = 1.0 - q;
    d.risk_threshold = 1.0 - t_.beta_h;
    d.discrepancy = out.human ? in.discrepancy : kNoValue;
    if (out.human) {
      d.help = true;
      d.reason = out.reason;
      d.record = true;  // only intervention steps join D
    }
    return d;
  }

  void AfterEpisode(const EpisodeResult& e) override {
    AddTransitions(e);
    // after each episode with > 25 autonomous values: δ_h = (1−α)-quantile of novelty, β_h =
    // α-quantile of Q, β_r = median Q (the authors' code; ALGORITHMS.md §8)
    if (novelty_log_.size() > 25) {
      t_.delta_h = ThriftyQuantile(novelty_log_, 1.0 - options().target_rate);
      if (options().q_learning && q_.Trained()) {
        t_.beta_h = ThriftyQuantile(q_log_, options().target_rate);
        t_.beta_r = ThriftyQuantile(q_log_, 0.5);
      }
    }
  }

  void AddExtras(learners::IterationRecord& r) const override {
    r.extras.push_back({"delta_h", t_.delta_h});
    r.extras.push_back({"beta_h", t_.beta_h});
    r.extras.push_back({"beta_r", t_.beta_r});
    r.extras.push_back({"delta_r", t_.delta_r});
    r.extras.push_back({"target_rate", options().target_rate});
    r.extras.push_back({"q_loss", q_loss_});
  }

 private:
  static QRiskOptions QOptions(const ImitationOptions& o, uint64_t seed) {
    QRiskOptions q;
    q.gamma = o.gamma;
    q.steps = o.q_steps;
    q.seed = seed;
    return q;
  }
  double Novelty(const Eigen::VectorXd& o) const { return ensemble() ? ensemble()->Doubt(o) : 0.0; }
  void AddTransitions(const EpisodeResult& e) {
    const ActionSpace& space = problem().environment->Actions();
    for (size_t k = 0; k < e.steps.size(); ++k) {
      const StepRecord& st = e.steps[k];
      const Eigen::VectorXd& next = k + 1 < e.steps.size() ? e.steps[k + 1].observation : e.final_observation;
      // r = 1 only on reaching the goal; the goal and a fatal end are terminal, a time limit is not
      const bool time_limit = static_cast<int>(k) + 1 >= problem().environment->MaxSteps();
      const bool terminal = st.outcome.done && (st.outcome.success || !time_limit);
      q_data_.push_back({st.observation, ActionVector(st.applied, space), next, st.outcome.success ? 1.0 : 0.0,
                         terminal});
    }
  }

  QRisk q_;
  std::vector<QTransition> q_data_;
  ThriftyThresholds t_;
  ThriftySwitch switch_;
  std::vector<double> novelty_log_, q_log_;
  double q_loss_ = 0.0;
};

}  // namespace

std::unique_ptr<InteractiveLearner> MakeVariant(Variant variant, const ImitationOptions& options,
                                                ImitationProblem&& problem) {
  switch (variant) {
    case Variant::kBc: return std::make_unique<Bc>(variant, options, std::move(problem));
    case Variant::kDagger: return std::make_unique<Dagger>(variant, options, std::move(problem));
    case Variant::kHgDagger: return std::make_unique<HgDagger>(variant, options, std::move(problem));
    case Variant::kEnsembleDagger: return std::make_unique<EnsembleDagger>(variant, options, std::move(problem));
    case Variant::kSafeDagger: return std::make_unique<SafeDagger>(variant, options, std::move(problem));
    case Variant::kThriftyDagger: return std::make_unique<ThriftyDagger>(variant, options, std::move(problem));
  }
  return nullptr;
}

}  // namespace apprentice::imitation::detail
