// The iteration loop shared by behavioural cloning and the DAgger family (dagger_family.h):
// Ross, Gordon & Bagnell 2011, Algorithm 3.1 — roll out, aggregate D ← D ∪ D_i, retrain on D —
// with each variant's gate deciding who acts and what is recorded (gated_learners.cpp).

#include "engine/imitation/dagger_family.h"

#include <chrono>
#include <cmath>

#include "engine/assert.h"
#include "engine/imitation/dagger_family_internal.h"

namespace apprentice::imitation {

const char* VariantId(Variant v) {
  switch (v) {
    case Variant::kBc: return "bc";
    case Variant::kDagger: return "dagger";
    case Variant::kHgDagger: return "hg-dagger";
    case Variant::kEnsembleDagger: return "ensemble-dagger";
    case Variant::kSafeDagger: return "safe-dagger";
    case Variant::kThriftyDagger: return "thrifty-dagger";
  }
  return "?";
}

namespace detail {

namespace {

bool NeedsEnsemble(Variant v) {
  return v == Variant::kHgDagger || v == Variant::kEnsembleDagger || v == Variant::kThriftyDagger;
}

uint64_t TrainingSeed(uint64_t seed, int iteration, int episode) {
  return seed * 1000003ULL + static_cast<uint64_t>(iteration) * 1009ULL + static_cast<uint64_t>(episode);
}
// the validation roll-outs start from the same seeds every iteration (so scores compare)
uint64_t ValidationSeed(uint64_t seed, int k) { return seed * 7919ULL + 50000000ULL + static_cast<uint64_t>(k); }

bool IsIntervention(Reason r) {
  return r == Reason::kNovel || r == Reason::kRisky || r == Reason::kPersonTookOver || r == Reason::kDiscrepancy ||
         r == Reason::kUnsafe;
}

}  // namespace

InteractiveLearner::InteractiveLearner(Variant variant, const ImitationOptions& options, ImitationProblem&& problem)
    : variant_(variant), options_(options), problem_(std::move(problem)), core_(problem_), rng_(problem_.seed) {
  if (NeedsEnsemble(variant_) && problem_.policy.members < 2) problem_.policy.members = 5;
  data_ = problem_.demonstrations;
  data_.actions = problem_.environment->Actions();
  data_.observation_names = problem_.environment->ObservationNames();
  core_.Counters().dataset_size = data_.size();
  core_.Counters().target_rate = variant_ == Variant::kThriftyDagger ? options_.target_rate : 0.0;
  published_data_ = std::make_shared<const Dataset>(data_);
  core_.AddVisits(data_);
  core_.PublishCounters("ready: " + std::to_string(data_.size()) + " demonstration samples");
}

bool InteractiveLearner::Done() const {
  const int budget = variant_ == Variant::kBc ? 1 : options_.iterations;
  return static_cast<int>(history_.size()) >= budget;
}

learners::LearnedResult InteractiveLearner::Learned() const {
  learners::LearnedResult r;
  r.converged = Done();
  return r;
}

std::shared_ptr<const Dataset> InteractiveLearner::LatestDataset() const {
  std::lock_guard lock(published_mutex_);
  return published_data_;
}

std::shared_ptr<const Policy> InteractiveLearner::LearnedPolicy() const {
  std::lock_guard lock(published_mutex_);
  return published_policy_;
}

Result<FitReport> InteractiveLearner::Fit(const Dataset& data, std::stop_token stop) {
  const int observation_size = static_cast<int>(problem_.environment->ObservationNames().size());
  std::unique_ptr<Policy> fresh;
  if (problem_.policy.members >= 2) {
    Result<std::unique_ptr<EnsemblePolicy>> e = MakeEnsemble(problem_.policy, data.actions, observation_size);
    if (!e) return e.error();
    fresh = std::move(*e);
  } else {
    Result<std::unique_ptr<Policy>> p = MakePolicy(problem_.policy, data.actions, observation_size);
    if (!p) return p.error();
    fresh = std::move(*p);
  }
  FitOptions fo;
  fo.seed = problem_.seed * 31 + static_cast<uint64_t>(iteration());
  fo.epochs = problem_.policy.epochs;
  fo.validation_fraction = data.size() >= 10 ? options_.validation_fraction : 0.0;
  fo.stop = stop;
  Result<FitReport> report = fresh->Fit(data, fo);
  if (!report) return report.error();
  policy_ = std::shared_ptr<Policy>(std::move(fresh));
  last_fit_ = *report;
  core_.Counters().loss = report->training_loss;
  return report;
}

Status InteractiveLearner::EnsureInitialPolicy(std::stop_token stop) {
  if (policy_) return Status::Ok();
  Dataset initial = data_;
  if (initial.empty()) {
    // no demonstrations: the expert drives the first episodes, recorded as demonstrations
    if (!problem_.expert) return Error{std::string(VariantId(variant_)) + ": no demonstrations and no expert to make them"};
    const Gate demonstrate = [](StepState&) -> Result<GateDecision> {
      GateDecision d;
      d.actor = Actor::kExpert;
      d.reason = Reason::kDemonstration;
      d.record = true;
      return d;
    };
    for (int e = 0; e < std::max(1, options_.episodes); ++e) {
      Result<EpisodeResult> r = core_.RunEpisode(TrainingSeed(problem_.seed, 0, e), core_.Counters().episode + 1,
                                                 nullptr, demonstrate, stop);
      if (!r) return r.error();
      if (Status s = initial.Append(r->samples); !s) return s;
    }
  }
  Dataset fit_on = initial;
  held_out_.clear();
  if (HoldsOutInitially() && initial.size() >= 20) {
    // ThriftyDAgger: shuffle, fit on 90 %, keep 10 % for δ_h (the authors' held-out set)
    std::vector<Sample> all = initial.samples;
    for (size_t i = all.size(); i > 1; --i) std::swap(all[i - 1], all[static_cast<size_t>(rng_.UniformInt(static_cast<int64_t>(i)))]);
    const size_t keep = static_cast<size_t>(0.9 * static_cast<double>(all.size()));
    fit_on.samples.assign(all.begin(), all.begin() + static_cast<long>(keep));
    held_out_.assign(all.begin() + static_cast<long>(keep), all.end());
  }
  Result<FitReport> fit = Fit(fit_on, stop);
  if (!fit) return fit.error();
  data_ = std::move(initial);
  if (Status s = AfterFit(true, stop); !s) return s;
  return Status::Ok();
}

Result<std::vector<EpisodeResult>> InteractiveLearner::Evaluate(std::stop_token stop) {
  std::vector<EpisodeResult> episodes;
  const Gate autonomous = [](StepState&) -> Result<GateDecision> { return GateDecision{}; };
  for (int k = 0; k < options_.eval_episodes; ++k) {
    Result<EpisodeResult> r =
        core_.RunEpisode(ValidationSeed(problem_.seed, k), -1 - k, policy_.get(), autonomous, stop, /*publish=*/false);
    if (!r) return r.error();
    episodes.push_back(std::move(*r));
  }
  return episodes;
}

Result<std::shared_ptr<const learners::IterationRecord>> InteractiveLearner::Step(std::stop_token stop) {
  APPRENTICE_ASSERT(!Done() && "Step called on a finished imitation learner");
  const auto started = std::chrono::steady_clock::now();
  const int i = iteration();
  core_.Counters().iteration = i;
  if (Status s = EnsureInitialPolicy(stop); !s) return s.error();

  int new_samples = 0, rollout_successes = 0, rollout_episodes = 0, steps_taken = 0, autonomous = 0;
  int novel = 0, risky = 0, person = 0, other = 0;
  if (variant_ != Variant::kBc) {
    BeginIteration(i);
    Dataset merged = data_;
    const Gate gate = [this](StepState& s) { return Decide(s); };
    for (int e = 0; e < options_.episodes || (options_.steps > 0 && steps_taken < options_.steps); ++e) {
      if (options_.steps > 0 && steps_taken >= options_.steps) break;
      BeginEpisode();
      const int episode = core_.Counters().episode + 1;
      Result<EpisodeResult> r = core_.RunEpisode(TrainingSeed(problem_.seed, i, e), episode, policy_.get(), gate, stop);
      if (!r) return r.error();
      AfterEpisode(*r);
      ++rollout_episodes;
      rollout_successes += r->success ? 1 : 0;
      steps_taken += static_cast<int>(r->steps.size());
      Actor previous = Actor::kRobot;
      for (const StepRecord& st : r->steps) {
        if (st.actor == Actor::kRobot) ++autonomous;
        if (st.actor != Actor::kRobot && previous == Actor::kRobot && IsIntervention(st.reason)) {
          if (st.reason == Reason::kNovel) ++novel;
          else if (st.reason == Reason::kRisky) ++risky;
          else if (st.reason == Reason::kPersonTookOver) ++person;
          else ++other;
        }
        previous = st.actor;
      }
      new_samples += r->samples.size();
      if (Status s = merged.Append(r->samples); !s) return s.error();
    }
    Result<FitReport> fit = Fit(merged, stop);
    if (!fit) return fit.error();
    data_ = std::move(merged);
    if (Status s = AfterFit(false, stop); !s) return s.error();
  }
  core_.Counters().dataset_size = data_.size();

  Result<std::vector<EpisodeResult>> eval = Evaluate(stop);
  if (!eval) return eval.error();
  int eval_successes = 0;
  for (const EpisodeResult& e : *eval) eval_successes += e.success ? 1 : 0;
  const double success_rate = eval->empty() ? 0.0 : static_cast<double>(eval_successes) / static_cast<double>(eval->size());
  if (Status s = AfterEvaluation(*eval, stop); !s) return s.error();

  // Ross et al. 2011: return the best π̂_i on validation (ties: the later one, trained on more data)
  if (success_rate >= best_score_) {
    best_score_ = success_rate;
    best_ = policy_;
  }

  auto record = std::make_shared<learners::IterationRecord>();
  record->iteration = i;
  record->objective_name = "success_rate";
  record->objective = success_rate;
  const double nan = std::nan("");
  record->extras = {{"beta", beta_},
                    {"new_samples", new_samples},
                    {"dataset_size", data_.size()},
                    {"rollout_success", rollout_episodes ? static_cast<double>(rollout_successes) / rollout_episodes : nan},
                    {"success_rate", success_rate},
                    {"expert_queries", core_.ExpertQueries()},
                    {"interventions", novel + risky + person + other},
                    {"novel", novel},
                    {"risky", risky},
                    {"person", person},
                    {"other", other},
                    {"autonomous_fraction", steps_taken ? static_cast<double>(autonomous) / steps_taken : nan},
                    {"training_loss", last_fit_.training_loss},
                    {"validation_loss", last_fit_.validation_loss}};
  AddExtras(*record);
  record->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  history_.push_back(record);
  record->converged = Done();
  {
    std::lock_guard lock(published_mutex_);
    published_data_ = std::make_shared<const Dataset>(data_);
    published_policy_ = variant_ == Variant::kDagger ? best_ : std::shared_ptr<const Policy>(policy_);
  }
  core_.PublishCounters("iteration " + std::to_string(i) + " done: success " + std::to_string(eval_successes) + "/" +
                        std::to_string(eval->size()) + ", |D| = " + std::to_string(data_.size()));
  return std::shared_ptr<const learners::IterationRecord>(record);
}

}  // namespace detail

Result<std::unique_ptr<ImitationLearner>> MakeImitationLearner(Variant variant, const ImitationOptions& options,
                                                               ImitationProblem&& problem) {
  const std::string id = VariantId(variant);
  if (!problem.environment) return Error{id + ": the task offers no environment"};
  if (options.iterations < 1) return Error{id + ": iterations must be at least 1"};
  if (options.episodes < 0 || options.eval_episodes < 0) return Error{id + ": episodes must not be negative"};
  const bool answers = problem.person && problem.person->Answers();
  switch (variant) {
    case Variant::kBc:
      if (problem.demonstrations.empty() && !problem.expert) return Error{id + ": no demonstrations and no expert to make them"};
      break;
    case Variant::kDagger:
    case Variant::kEnsembleDagger:
    case Variant::kSafeDagger:
      // these label (or compare with) the expert at every visited state
      if (!problem.expert) return Error{id + ": needs the task's expert (an algorithmic supervisor)"};
      break;
    case Variant::kHgDagger:
      if (!problem.person) return Error{id + ": needs a person to take over (the workbench's keyboard or a scripted person)"};
      if (problem.demonstrations.empty() && !problem.expert) return Error{id + ": no demonstrations and no expert to make them"};
      break;
    case Variant::kThriftyDagger:
      if (!problem.expert && !answers) return Error{id + ": needs an expert or a person who answers requests for help"};
      if (problem.demonstrations.empty() && !problem.expert) return Error{id + ": no demonstrations and no expert to make them"};
      break;
  }
  if (!problem.demonstrations.empty() && !problem.demonstrations.observation_names.empty() &&
      problem.demonstrations.observation_names != problem.environment->ObservationNames())
    return Error{id + ": the demonstrations' observations do not match the environment's"};
  return std::unique_ptr<ImitationLearner>(detail::MakeVariant(variant, options, std::move(problem)));
}

}  // namespace apprentice::imitation
