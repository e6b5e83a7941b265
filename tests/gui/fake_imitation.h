#pragma once
// A scripted imitation learner for the workbench's tests (tests/gui/imitation_test.cpp): it
// drives a real task Environment with fixed actions, lets the workbench's Person take over (and
// then applies the person's keys through the task's HumanControl), and publishes LiveFrames whose
// gauges follow a fixed script: novelty and risk curves with constant thresholds, a request for
// help (novel, then risky) at fixed steps of every 60, the expert answering after a few steps.
// Deterministic for a deterministic environment. Nothing here is an algorithm: the workbench's
// drawing of a learner is tested against it, the learners themselves in tests/imitation.

#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>

#include "engine/imitation/learner.h"
#include "engine/learners/run.h"
#include "gui/imitation.h"
#include "tasks/task.h"

namespace apprentice::gui::testing {

namespace im = imitation;

class FakeImitationLearner final : public im::ImitationLearner {
 public:
  using Action = im::Action;
  static constexpr int kStepsPerIteration = 47;  // two iterations end inside a request for help
  static constexpr int kGaugeWindow = 150;
  static constexpr double kNoveltyThreshold = 0.5, kRiskThreshold = 0.4;

  /// `where`: the robot's position in the world for the data set's dots.
  FakeImitationLearner(im::ImitationProblem problem, int iterations,
                       std::function<Eigen::Vector2d(const im::Environment&)> where)
      : problem_(std::move(problem)), iterations_(iterations), where_(std::move(where)) {
    problem_.environment->Reset(problem_.seed);
    dataset_.actions = problem_.environment->Actions();
    dataset_.observation_names = problem_.environment->ObservationNames();
    auto first = std::make_shared<im::LiveFrame>();
    problem_.environment->Draw(&first->scene);
    first->status = "not started";
    live_ = std::move(first);
    published_data_ = std::make_shared<im::Dataset>(dataset_);
  }

  std::string Name() const override { return "fake-imitation"; }
  bool Done() const override { return static_cast<int>(history_.size()) >= iterations_; }
  const std::vector<learners::RecordPtr>& History() const override { return history_; }
  learners::LearnedResult Learned() const override { return {}; }
  std::shared_ptr<const im::LiveFrame> Live() const override {
    std::lock_guard lock(mutex_);
    return live_;
  }
  std::shared_ptr<const im::Dataset> LatestDataset() const override {
    std::lock_guard lock(mutex_);
    return published_data_;
  }
  std::shared_ptr<const im::Policy> LearnedPolicy() const override { return nullptr; }

  Result<learners::RecordPtr> Step(std::stop_token stop) override {
    const int iteration = static_cast<int>(history_.size()) + 1;
    for (int k = 0; k < kStepsPerIteration; ++k) {
      if (stop.stop_requested()) return Error{"stopped"};
      EnvironmentStep(iteration);
      if (problem_.steps_per_second > 0)
        std::this_thread::sleep_for(std::chrono::duration<double>(1.0 / problem_.steps_per_second));
    }
    auto record = std::make_shared<learners::IterationRecord>();
    record->iteration = iteration;
    record->objective_name = "loss";
    record->objective = loss_;
    history_.push_back(record);
    return learners::RecordPtr(record);
  }

  /// What the robot does at every step (continuous spaces: the middle, the first component at 60 %).
  static im::Action RobotAction(const im::Environment& env, int t) {
    const im::ActionSpace& a = env.Actions();
    im::Action out;
    if (a.Discrete()) {
      out.index = (t / 5) % a.discrete;
    } else {
      out.value = (a.low + a.high) * 0.5;
      if (out.value.size() > 0) out.value[0] = a.low[0] + 0.6 * (a.high[0] - a.low[0]);  // a gentle push
    }
    return out;
  }

 private:
  void EnvironmentStep(int iteration) {
    im::Environment& env = *problem_.environment;
    const double t = t_;
    im::GaugeSample g;
    g.episode = episode_;
    g.step = step_;
    g.novelty = 0.32 + 0.28 * std::sin(0.105 * t);
    g.risk = 0.25 + 0.2 * std::cos(0.07 * t);
    g.discrepancy = std::nan("");
    g.novelty_threshold = kNoveltyThreshold;
    g.risk_threshold = kRiskThreshold;
    const int phase = t_ % 60;
    const bool person = problem_.person && problem_.person->WantsControl(env);
    // the script of every 60 steps: robot; asks (novel) at 30; the expert answers 36..47; robot
    im::Reason request = im::Reason::kNone;
    if (phase >= 30 && phase < 36) request = im::Reason::kNovel;
    if (phase >= 52 && phase < 56) request = im::Reason::kRisky;
    const bool asking = !person && request != im::Reason::kNone;
    if (problem_.person && asking != asking_) problem_.person->HelpRequested(asking, request);
    asking_ = asking;
    im::Action action = RobotAction(env, t_);
    if (person) {
      g.actor = im::Actor::kPerson, g.reason = im::Reason::kPersonTookOver;
      if (std::optional<im::Action> keys = problem_.person->Act(env)) action = *keys;
    } else if (phase >= 36 && phase < 48) {
      g.actor = im::Actor::kExpert, g.reason = im::Reason::kNovel;
    } else {
      g.actor = im::Actor::kRobot, g.reason = asking ? request : im::Reason::kNone;
    }
    if (g.actor != last_actor_) {
      if (g.actor == im::Actor::kPerson) ++person_takeovers_;
      if (g.actor == im::Actor::kExpert) ++novel_takeovers_;
    }
    last_actor_ = g.actor;
    (g.actor == im::Actor::kRobot ? autonomous_ : supervised_) += 1;
    im::Sample s;
    s.observation = env.Observe();
    s.action = action;
    s.acted = action;
    s.actor = g.actor;
    s.reason = g.reason;
    s.episode = episode_;
    s.step = step_;
    s.position = where_(env);
    dataset_.samples.push_back(std::move(s));
    const im::StepOutcome outcome = env.Step(action);
    ++t_, ++step_;
    if (outcome.done || step_ >= env.MaxSteps()) env.Reset(problem_.seed + static_cast<uint64_t>(++episode_)), step_ = 0;
    gauges_.push_back(g);
    if (static_cast<int>(gauges_.size()) > kGaugeWindow) gauges_.erase(gauges_.begin());
    loss_ = 1.0 / (1.0 + 0.05 * t);
    auto f = std::make_shared<im::LiveFrame>();
    f->iteration = iteration;
    f->episode = episode_;
    f->step = step_;
    f->actor = g.actor;
    f->reason = g.reason;
    f->asking_for_help = asking;
    env.Draw(&f->scene);
    f->gauges = gauges_;
    f->dataset_size = dataset_.size();
    f->interventions_novel = novel_takeovers_;
    f->interventions_person = person_takeovers_;
    f->autonomous_steps = autonomous_;
    f->supervised_steps = supervised_;
    f->target_rate = 0.25;
    f->loss = loss_;
    f->status = "episode " + std::to_string(episode_) + ", step " + std::to_string(step_);
    auto data = std::make_shared<im::Dataset>(dataset_);
    std::lock_guard lock(mutex_);
    live_ = std::move(f);
    published_data_ = std::move(data);
  }

  im::ImitationProblem problem_;
  int iterations_;
  std::function<Eigen::Vector2d(const im::Environment&)> where_;
  std::vector<learners::RecordPtr> history_;
  im::Dataset dataset_;
  std::vector<im::GaugeSample> gauges_;
  int t_ = 0, step_ = 0, episode_ = 0;
  int autonomous_ = 0, supervised_ = 0, novel_takeovers_ = 0, person_takeovers_ = 0;
  im::Actor last_actor_ = im::Actor::kRobot;
  bool asking_ = false;
  double loss_ = 1.0;
  mutable std::mutex mutex_;  // guards the two below
  std::shared_ptr<const im::LiveFrame> live_;
  std::shared_ptr<const im::Dataset> published_data_;
};

/// The fake's registry entry: an imitation learner (environment, no planner) with an iteration budget.
inline learners::LearnerInfo FakeImitationInfo() {
  learners::LearnerInfo info;
  info.id = "fake-imitation";
  info.label = "Scripted imitation learner (tests)";
  info.description = "Drives with fixed actions and publishes scripted gauges.";
  info.params = {{"iterations", "iterations", learners::ParamKind::kInt, 3, 1, 100, false, {}, "iterations"}};
  info.requirements.environment = true;
  info.requirements.no_planner = true;
  return info;
}

/// A backend that offers the fake for every task with an environment and builds it on the task's
/// environment with the workbench's person and rate; `where` places the data set's dots.
inline ImitationBackend FakeImitationBackend(std::function<Eigen::Vector2d(const im::Environment&)> where) {
  ImitationBackend b;
  b.catalog = [](const tasks::Task& task) {
    std::vector<learners::LearnerInfo> out;
    if (task.MakeEnvironment()) out.push_back(FakeImitationInfo());
    return out;
  };
  b.build = [where](tasks::Task& task, const learners::LearnerInfo& info, const learners::ParamValues& params,
                    const ImitationHost& host) -> Result<learners::BuiltRun> {
    im::ImitationProblem problem;
    problem.environment = task.MakeEnvironment();
    if (!problem.environment) return Error{task.Id() + ": no environment"};
    problem.person = host.person;
    problem.human = task.Human();
    problem.steps_per_second = host.steps_per_second;
    problem.seed = 7;
    learners::BuiltRun built;
    built.run = std::make_unique<learners::LearnerRun>();
    built.run->learner_id = info.id;
    built.run->params = params;
    const int iterations = params.count("iterations") ? static_cast<int>(params.at("iterations")) : 3;
    built.run->budget = iterations;
    built.run->document_version = task.DocumentVersion();
    built.learner = std::make_unique<FakeImitationLearner>(std::move(problem), iterations, where);
    return built;
  };
  return b;
}

}  // namespace apprentice::gui::testing
