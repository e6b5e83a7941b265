// The learner thread: every iteration published, step mode, posted commands, cancellation,
// failures. Built again under ThreadSanitizer by `./build.sh test`.

#include "engine/learners/learner_runner.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "engine/learners/abbeel_ng.h"
#include "engine/learners/tabular_planner.h"
#include "engine/solvers.h"
#include "engine/visitation.h"
#include "tasks/gridworld/gridworld.h"

namespace apprentice::learners {
namespace {

using namespace std::chrono_literals;

// A learner with scripted behaviour: `budget` iterations, each taking `step_time` (polling the
// stop token), optionally failing or throwing at one iteration. Its objective is its `gain`
// times the iteration, so a posted command's effect shows in the next record.
class ScriptedLearner final : public Learner {
 public:
  int budget = 5;
  std::chrono::milliseconds step_time{0};
  int fail_at = -1;
  int throw_at = -1;
  double gain = 1.0;
  std::atomic<int> steps_started{0};

  std::string Name() const override { return "scripted"; }
  Result<std::shared_ptr<const IterationRecord>> Step(std::stop_token stop) override {
    ++steps_started;
    const int i = static_cast<int>(history_.size());
    const auto end = std::chrono::steady_clock::now() + step_time;
    while (std::chrono::steady_clock::now() < end) {
      if (stop.stop_requested()) return Error{"cancelled"};
      std::this_thread::sleep_for(1ms);
    }
    if (i == fail_at) return Error{"the planner found no path"};
    if (i == throw_at) throw std::runtime_error("boom");
    auto r = std::make_shared<IterationRecord>();
    r->iteration = i;
    r->objective_name = "score";
    r->objective = gain * i;
    r->converged = i + 1 == budget;
    history_.push_back(r);
    return std::shared_ptr<const IterationRecord>(r);
  }
  bool Done() const override { return static_cast<int>(history_.size()) >= budget; }
  const std::vector<std::shared_ptr<const IterationRecord>>& History() const override { return history_; }
  LearnedResult Learned() const override { return {}; }

 private:
  std::vector<std::shared_ptr<const IterationRecord>> history_;
};

// Waits (bounded) until `pred(snapshot)` holds; returns the last snapshot seen.
template <typename Pred>
std::shared_ptr<const LearnerSnapshot> WaitUntil(const LearnerRunner& runner, Pred pred,
                                                 std::chrono::milliseconds limit = 10s) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  auto snap = runner.Latest();
  while (!pred(*snap) && std::chrono::steady_clock::now() < deadline)
    snap = runner.WaitForNewer(snap->version, 50ms);
  return snap;
}

bool Ended(const LearnerSnapshot& s) {
  return s.state == RunnerState::kFinished || s.state == RunnerState::kFailed || s.state == RunnerState::kStopped;
}

TEST(LearnerRunner, StartsIdle) {
  LearnerRunner runner;
  EXPECT_EQ(runner.Latest()->state, RunnerState::kIdle);
  EXPECT_TRUE(runner.Latest()->history.empty());
}

TEST(LearnerRunner, RunsToTheEndAndPublishesEveryIteration) {
  LearnerRunner runner;
  auto learner = std::make_unique<ScriptedLearner>();
  learner->budget = 6;
  runner.Start(std::move(learner));
  std::vector<int64_t> seen_sizes;
  auto snap = runner.Latest();
  int64_t last_version = snap->version;
  while (!Ended(*snap)) {
    snap = runner.WaitForNewer(last_version, 5s);
    ASSERT_GT(snap->version, last_version) << "no progress within 5 s";
    last_version = snap->version;
    seen_sizes.push_back(static_cast<int64_t>(snap->history.size()));
  }
  EXPECT_EQ(snap->state, RunnerState::kFinished);
  ASSERT_EQ(snap->history.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(snap->history[i]->iteration, i);
  EXPECT_EQ(snap->learner, "scripted");
  // sizes never shrink
  for (size_t i = 1; i < seen_sizes.size(); ++i) EXPECT_GE(seen_sizes[i], seen_sizes[i - 1]);
}

TEST(LearnerRunner, StepOnceRunsExactlyOneIteration) {
  LearnerRunner runner;
  auto learner = std::make_unique<ScriptedLearner>();
  ScriptedLearner* raw = learner.get();
  runner.Start(std::move(learner), /*paused=*/true);
  std::this_thread::sleep_for(30ms);
  EXPECT_EQ(raw->steps_started.load(), 0) << "a paused runner must not iterate";
  for (size_t want = 1; want <= 3; ++want) {
    runner.StepOnce();
    auto snap = WaitUntil(runner, [&](const LearnerSnapshot& s) { return s.history.size() >= want; });
    ASSERT_EQ(snap->history.size(), want);
    EXPECT_EQ(snap->state, RunnerState::kPaused);
    std::this_thread::sleep_for(20ms);
    EXPECT_EQ(runner.Latest()->history.size(), want) << "one step, then pause again";
  }
  runner.Resume();
  auto done = WaitUntil(runner, Ended);
  EXPECT_EQ(done->state, RunnerState::kFinished);
  EXPECT_EQ(done->history.size(), 5u);
}

TEST(LearnerRunner, PostedCommandsAreAppliedBeforeTheNextIteration) {
  LearnerRunner runner;
  runner.Start(std::make_unique<ScriptedLearner>(), /*paused=*/true);
  runner.StepOnce();
  WaitUntil(runner, [](const LearnerSnapshot& s) { return s.history.size() >= 1; });
  runner.Post([](Learner& l) { static_cast<ScriptedLearner&>(l).gain = 10.0; });
  runner.StepOnce();
  auto snap = WaitUntil(runner, [](const LearnerSnapshot& s) { return s.history.size() >= 2; });
  ASSERT_EQ(snap->history.size(), 2u);
  EXPECT_DOUBLE_EQ(snap->history[0]->objective, 0.0);
  EXPECT_DOUBLE_EQ(snap->history[1]->objective, 10.0);  // gain 10 × iteration 1
}

TEST(LearnerRunner, StopCancelsALongIterationWithinOneSecond) {
  LearnerRunner runner;
  auto learner = std::make_unique<ScriptedLearner>();
  ScriptedLearner* raw = learner.get();
  learner->step_time = 60s;
  runner.Start(std::move(learner));
  while (raw->steps_started.load() == 0) std::this_thread::sleep_for(1ms);
  const auto t0 = std::chrono::steady_clock::now();
  runner.Stop();
  const auto elapsed = std::chrono::steady_clock::now() - t0;
  EXPECT_LT(elapsed, 1s);
  EXPECT_EQ(runner.Latest()->state, RunnerState::kStopped);
}

TEST(LearnerRunner, FailuresAndExceptionsArePublished) {
  {
    LearnerRunner runner;
    auto learner = std::make_unique<ScriptedLearner>();
    learner->fail_at = 2;
    runner.Start(std::move(learner));
    auto snap = WaitUntil(runner, Ended);
    EXPECT_EQ(snap->state, RunnerState::kFailed);
    EXPECT_EQ(snap->status, "failed: the planner found no path");
    EXPECT_EQ(snap->history.size(), 2u);
  }
  {
    LearnerRunner runner;
    auto learner = std::make_unique<ScriptedLearner>();
    learner->throw_at = 1;
    runner.Start(std::move(learner));
    auto snap = WaitUntil(runner, Ended);
    EXPECT_EQ(snap->state, RunnerState::kFailed);
    EXPECT_EQ(snap->status, "failed: boom");
  }
}

TEST(LearnerRunner, RestartReplacesTheRunningLearner) {
  LearnerRunner runner;
  auto slow = std::make_unique<ScriptedLearner>();
  slow->step_time = 60s;
  runner.Start(std::move(slow));
  auto fast = std::make_unique<ScriptedLearner>();
  fast->budget = 2;
  const auto t0 = std::chrono::steady_clock::now();
  runner.Start(std::move(fast));
  auto snap = WaitUntil(runner, Ended);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);
  EXPECT_EQ(snap->state, RunnerState::kFinished);
  EXPECT_EQ(snap->history.size(), 2u);
}

TEST(LearnerRunner, RunsARealProjectionLearner) {
  const auto world = tasks::gridworld::AbbeelNgWorld(4, 16, 4);
  const engine::TabularMdp mdp = tasks::gridworld::BuildMdp(world).value();
  const auto expert = engine::SolveValueIteration(mdp, engine::LinearReward(mdp, world.true_weights));
  const Eigen::VectorXd mu_e = engine::FeatureExpectations(mdp, expert.greedy).value() * (1.0 - mdp.gamma);
  TabularPlanner planner(mdp);
  AbbeelNgOptions options;
  options.max_iterations = 12;
  auto learner = AbbeelNgLearner::Create(planner, mu_e, options);
  ASSERT_TRUE(learner.ok()) << learner.error().message;
  LearnerRunner runner;
  runner.Start(std::move(*learner));
  auto snap = WaitUntil(runner, Ended, 60s);
  ASSERT_EQ(snap->state, RunnerState::kFinished) << snap->status;
  ASSERT_GE(snap->history.size(), 2u);
  for (size_t i = 2; i < snap->history.size(); ++i)
    EXPECT_LE(snap->history[i]->objective, snap->history[i - 1]->objective + 1e-12) << "margin at " << i;
  EXPECT_EQ(snap->learned.lambda.size(), static_cast<Eigen::Index>(snap->learned.policies.size()));
}

}  // namespace
}  // namespace apprentice::learners
