// The roll-out core (rollout.h): episodes, gates, labels, help requests, pacing, live frames.

#include "engine/imitation/rollout.h"

#include "engine/imitation/placed.h"

#include <chrono>
#include <condition_variable>
#include <cstdio>

namespace apprentice::imitation {

namespace {

// sleeps `seconds` unless `stop` is requested first; false when stopped
bool SleepUnlessStopped(double seconds, std::stop_token stop) {
  if (seconds <= 0) return !stop.stop_requested();
  std::mutex m;
  std::condition_variable_any cv;
  std::unique_lock lock(m);
  cv.wait_for(lock, stop, std::chrono::duration<double>(seconds), [] { return false; });
  return !stop.stop_requested();
}

bool IsIntervention(Reason r) {
  return r == Reason::kNovel || r == Reason::kRisky || r == Reason::kPersonTookOver || r == Reason::kDiscrepancy ||
         r == Reason::kUnsafe;
}

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

Result<Action> StepState::ExpertAction() {
  if (!expert_action_) {
    if (!expert_ || !env) {
      expert_action_ = Result<Action>(Error{"no expert to ask"});
    } else {
      expert_action_ = expert_->Act(*env);
      if (queries_) ++*queries_;
    }
  }
  return *expert_action_;
}

std::optional<Action> StepState::PersonAction() {
  if (!person_action_) person_action_ = person_ && env ? person_->Act(*env) : std::nullopt;
  return *person_action_;
}

std::string ControlPhrase(Actor actor, Reason reason) {
  std::string s = ActorName(actor);
  if (reason != Reason::kNone) s += std::string(" (") + ReasonName(reason) + ")";
  return s;
}

RolloutCore::RolloutCore(ImitationProblem& problem) : problem_(problem) {
  gauges_.reserve(kGaugeCapacity);
  live_ = std::make_shared<const LiveFrame>(counters_);
}

std::shared_ptr<const LiveFrame> RolloutCore::Live() const {
  std::lock_guard lock(live_mutex_);
  return live_;
}

void RolloutCore::Publish(const std::string& status) {
  auto frame = std::make_shared<LiveFrame>(counters_);
  frame->scene = scene_;
  frame->status = status;
  frame->visits.reserve(visit_chunks_.size() + 1);
  frame->visits = visit_chunks_;
  if (!open_visits_.empty()) frame->visits.push_back(std::make_shared<const std::vector<Visit>>(open_visits_));
  // the ring buffer, oldest first
  frame->gauges.reserve(gauges_.size());
  if (gauges_.size() < kGaugeCapacity) {
    frame->gauges = gauges_;
  } else {
    frame->gauges.insert(frame->gauges.end(), gauges_.begin() + static_cast<long>(gauge_next_), gauges_.end());
    frame->gauges.insert(frame->gauges.end(), gauges_.begin(), gauges_.begin() + static_cast<long>(gauge_next_));
  }
  std::lock_guard lock(live_mutex_);
  live_ = std::move(frame);
}

void RolloutCore::AddVisit(const Eigen::Vector2d& position, Actor actor) {
  open_visits_.push_back({position.cast<float>(), actor});
  if (open_visits_.size() < kVisitChunk) return;
  visit_count_ += open_visits_.size();
  visit_chunks_.push_back(std::make_shared<const std::vector<Visit>>(std::move(open_visits_)));
  open_visits_.clear();
  open_visits_.reserve(kVisitChunk);
  while (visit_count_ > kVisitCapacity) {  // the oldest go
    visit_count_ -= visit_chunks_.front()->size();
    visit_chunks_.erase(visit_chunks_.begin());
  }
}

void RolloutCore::AddVisits(const Dataset& data) {
  for (const Sample& s : data.samples)
    if (!s.position.isZero()) AddVisit(s.position, s.actor);  // (0, 0): no place (placed.h)
}

void RolloutCore::PublishCounters(const std::string& status) { Publish(status); }

bool RolloutCore::Pace(std::stop_token stop, bool person) {
  double rate = problem_.steps_per_second;
  if (person && rate <= 0) rate = 10.0;  // learner.h: a person in control runs at 10 Hz by default
  return SleepUnlessStopped(rate > 0 ? 1.0 / rate : 0.0, stop);
}

Result<EpisodeResult> RolloutCore::RunEpisode(uint64_t seed, int episode, const Policy* robot, const Gate& gate,
                                              std::stop_token stop, bool publish) {
  Environment& env = *problem_.environment;
  EpisodeResult result;
  result.samples.actions = env.Actions();
  result.samples.observation_names = env.ObservationNames();
  env.Reset(seed);
  if (problem_.person) problem_.person->NewEpisode(env);
  Actor previous = Actor::kRobot;
  bool asking = false;
  Reason asking_reason = Reason::kNone;
  std::optional<Action> last_applied;
  const auto end_request = [&] {
    if (asking && problem_.person) problem_.person->HelpRequested(false, asking_reason);
    asking = false;
  };
  for (int t = 0; t < env.MaxSteps(); ++t) {
    if (stop.stop_requested()) {
      end_request();
      if (publish) Publish("stopped");
      return Error{"stopped"};
    }
    StepState s;
    s.episode = episode;
    s.step = t;
    s.env = &env;
    s.observation = env.Observe();
    s.previous = previous;
    s.expert_ = problem_.expert.get();
    s.queries_ = &expert_queries_;
    s.person_ = problem_.person;
    const std::optional<Eigen::Vector2d> position = PositionOf(env);  // where it observed (placed.h)
    if (robot && robot->Fitted()) s.robot = robot->Act(s.observation);
    Result<GateDecision> verdict = gate(s);
    if (!verdict) {
      end_request();
      return verdict.error();
    }
    GateDecision d = *verdict;

    // a request for help: the person answers when present and willing, else the expert
    if (d.help) {
      if (!asking && problem_.person) problem_.person->HelpRequested(true, d.reason);
      asking = true, asking_reason = d.reason;
      d.actor = (problem_.person && problem_.person->Answers()) ? Actor::kPerson
                : s.HasExpert()                                  ? Actor::kExpert
                                                                 : Actor::kRobot;
      if (d.actor == Actor::kRobot) d.record = false;  // nobody to answer: the robot goes on
    } else {
      end_request();
    }
    if (d.actor == Actor::kRobot && !s.robot) return Error{"the robot has no policy yet, and the gate chose it"};

    // the action applied and the label
    Action applied;
    std::optional<Action> label;
    if (d.actor == Actor::kPerson) {
      std::optional<Action> a = s.PersonAction();
      // no key held: hold the last action (else the robot's, else the expert's)
      if (a) applied = *a;
      else if (last_applied) applied = *last_applied;
      else if (s.robot) applied = *s.robot;
      else if (Result<Action> e = s.ExpertAction(); e) applied = *e;
      else return Error{"the person gave no action and there is nothing else to apply"};
      label = applied;
    } else if (d.actor == Actor::kExpert) {
      Result<Action> e = s.ExpertAction();
      if (!e) return Error{"the expert: " + e.error().message};
      applied = *e;
      label = applied;
    } else {
      applied = *s.robot;
      if (d.record) {
        Result<Action> e = s.ExpertAction();
        if (!e) return Error{"the expert: " + e.error().message};
        label = *e;
      }
    }
    if (d.actor != Actor::kRobot && previous == Actor::kRobot && IsIntervention(d.reason)) {
      ++result.interventions;
      if (publish) {
        switch (d.reason) {
          case Reason::kNovel: ++counters_.interventions_novel; break;
          case Reason::kRisky: ++counters_.interventions_risky; break;
          case Reason::kPersonTookOver: ++counters_.interventions_person; break;
          default: ++counters_.interventions_other; break;
        }
      }
    }

    const StepOutcome outcome = env.Step(applied);
    if (problem_.person) problem_.person->Saw(env, applied, d.actor);
    if (outcome.collision) ++result.collisions;
    if (d.record && label) {
      Sample sample;
      sample.observation = s.observation;
      sample.action = *label;
      sample.acted = applied;
      sample.actor = d.actor;
      sample.reason = d.reason;
      sample.episode = episode;
      sample.step = t;
      if (position) sample.position = *position;
      result.samples.samples.push_back(std::move(sample));
    }
    result.steps.push_back({s.observation, applied, d.actor, d.reason, outcome, d});
    last_applied = applied;
    previous = d.actor;

    if (publish) {
      if (position) AddVisit(*position, d.actor);
      (d.actor == Actor::kRobot ? counters_.autonomous_steps : counters_.supervised_steps)++;
      counters_.episode = episode;
      counters_.step = t;
      counters_.actor = d.actor;
      counters_.reason = d.reason;
      counters_.asking_for_help = asking;
      GaugeSample g{episode, t, d.actor, d.reason, d.novelty, d.risk, d.discrepancy, d.novelty_threshold,
                    d.risk_threshold};
      if (gauges_.size() < kGaugeCapacity) {
        gauges_.push_back(g);
      } else {
        gauges_[gauge_next_] = g;
        gauge_next_ = (gauge_next_ + 1) % kGaugeCapacity;
      }
      scene_.Clear();
      env.Draw(&scene_);
      std::string status = "iteration " + std::to_string(counters_.iteration) + ", episode " +
                           std::to_string(episode) + ", step " + std::to_string(t) + ": " +
                           ControlPhrase(d.actor, d.reason);
      if (!std::isnan(d.novelty))
        status += ", novelty " + Number(d.novelty) +
                  (std::isnan(d.novelty_threshold) ? "" : (d.novelty > d.novelty_threshold ? " > " : " ≤ ") + Number(d.novelty_threshold));
      if (!std::isnan(d.risk))
        status += ", risk " + Number(d.risk) +
                  (std::isnan(d.risk_threshold) ? "" : (d.risk > d.risk_threshold ? " > " : " ≤ ") + Number(d.risk_threshold));
      Publish(status);
      if (!Pace(stop, d.actor == Actor::kPerson)) {
        end_request();
        Publish("stopped");
        return Error{"stopped"};
      }
    }
    if (outcome.done) {
      result.success = outcome.success;
      break;
    }
  }
  end_request();
  result.final_observation = env.Observe();
  return result;
}

}  // namespace apprentice::imitation
