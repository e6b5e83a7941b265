// The helicopter in the workbench (tasks/helicopter/session.h, docs/helicopter.md, "The
// workbench"): the controller the session flies live is the receding-horizon iLQR on the learned
// model and reward (step for step the flight of an independent FlyReceding, not the TV-LQR's),
// the Learn tab's expert acts as that controller, and the apprenticeship loop runs on a worker
// thread, shows its progress, and can be cancelled and started again.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <stop_token>
#include <thread>

#include "tasks/helicopter/environment.h"
#include "tasks/helicopter/ilqr.h"
#include "tasks/helicopter/learning.h"
#include "tasks/helicopter/session.h"

namespace apprentice::tasks::helicopter {
namespace {

double MaxPositionGap(const std::vector<State>& a, const std::vector<State>& b) {
  double gap = 0.0;
  for (size_t t = 0; t < std::min(a.size(), b.size()); ++t) gap = std::max(gap, (a[t].head<2>() - b[t].head<2>()).norm());
  return gap;
}

TEST(HelicopterWorkbench, TheSessionFliesTheRecedingIlqrOnTheLearnedModelLiveInTheTrueSimulator) {
  HelicopterTask task;  // the flip preset
  const Result<Apprenticeship>& learned = task.Learned();
  ASSERT_TRUE(learned) << learned.error().message;
  const Apprenticeship& a = *learned;
  const int N = a.target.Size();
  // the replay at its last step: the live controller has flown the whole target, one step per 10 ms
  task.SetReplayStep(N - 1);
  task.Tick(0.0);
  ASSERT_EQ(task.LiveStep(), N - 1);
  const Flight& live = *task.LiveFlightSoFar();
  ASSERT_EQ(live.Size(), N - 1);
  // an independent flight of the receding iLQR (its own controller, model and simulator): the same
  // states, bit for bit (the simulator is deterministic)
  const Airfield& field = task.doc().airfield;
  const Flight ilqr = FlyReceding(LearnedStepModel(a.model), a.target, a.reward, field.gust, field.test_seed).flight;
  for (int t = 0; t < N - 1; ++t) ASSERT_EQ(live.states[static_cast<size_t>(t)], ilqr.states[static_cast<size_t>(t)]) << "step " << t;
  // and not the TV-LQR's, nor the iLQR on the true model's
  const double gap_tvlqr = MaxPositionGap(live.states, a.flight_tvlqr.states);
  const double gap_true = MaxPositionGap(live.states, a.flight_true_model.states);
  std::printf("live flight vs TV-LQR: %.4f m apart at most; vs the iLQR on the true model: %.4f m\n", gap_tvlqr, gap_true);
  EXPECT_GT(gap_tvlqr, 0.005);
  EXPECT_GT(gap_true, 1e-4);
  // the flight the session reports (a.error) is that flight too, and it flies the flip
  ASSERT_EQ(a.flight.Size(), N);
  for (int t = 0; t < N; ++t) ASSERT_EQ(a.flight.states[static_cast<size_t>(t)], ilqr.states[static_cast<size_t>(t)]) << "step " << t;
  EXPECT_TRUE(a.error.completed);
  EXPECT_LT(a.error.position, 0.3);
  EXPECT_EQ(task.Report()["controller"], "receding-horizon iLQR on the learned model");
  // the Learn tab's expert acts as the same controller: from the target's start, its action is the
  // iLQR plan's first control, not the TV-LQR's
  std::unique_ptr<imitation::Environment> env = task.MakeEnvironment();
  std::unique_ptr<imitation::Expert> expert = task.MakeExpert();
  ASSERT_TRUE(env && expert);
  env->Reset(field.test_seed);
  const Result<imitation::Action> act = expert->Act(*env);
  ASSERT_TRUE(act) << act.error().message;
  EXPECT_LT((act->value - ilqr.controls[0]).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((act->value - a.flight_tvlqr.controls[0]).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(HelicopterWorkbench, LearningReportsItsProgressAndStopsWhenAsked) {
  const std::vector<Flight> flights = LoadFlights(APPRENTICE_ASSETS_DIR "/helicopter/flights-flip.json").value();
  Airfield field;
  field.manoeuvre = "flip";
  std::stop_source stop;
  std::vector<std::pair<double, std::string>> seen;
  LearnControl control;
  control.stop = stop.get_token();
  control.progress = [&](double f, const char* stage) {
    seen.emplace_back(f, stage);
    if (std::string(stage) == "aligning the flights (DTW)") stop.request_stop();
  };
  const Result<Apprenticeship> cancelled = LearnManoeuvre(flights, field, Vehicle{}, control);
  ASSERT_FALSE(cancelled);
  EXPECT_EQ(cancelled.error().message, "cancelled");
  ASSERT_EQ(seen.size(), 2u) << "it stops at the first alignment after the stop";
  EXPECT_EQ(seen[0].second, "fitting the dynamics");
  EXPECT_LT(seen[1].first, 0.2);
}

TEST(HelicopterWorkbench, TheSessionLearnsOnAWorkerThreadShowsProgressAndCancels) {
  HelicopterTask task;
  // hosted, as in the workbench: the scene and the capabilities never wait for the learning
  TaskHost host;
  host.document_changed = [] {};
  task.SetHost(host);
  ASSERT_TRUE(task.OpenPreset("tail-in-funnel"));  // ≈ 0.7 s of DTW: still learning on the next line
  ASSERT_TRUE(task.Learning());
  EXPECT_EQ(task.Ready(), nullptr);
  EXPECT_EQ(task.MakeEnvironment(), nullptr) << "hosted, nothing is offered while learning";
  engine::DrawList list;
  task.Tick(1.0 / 60.0);
  task.Draw(&list);
  bool progress_shown = false;
  for (const engine::Text& t : list.texts) progress_shown |= t.text.rfind("Learning: ", 0) == 0;
  EXPECT_TRUE(progress_shown) << "the scene shows the learning's stage and percentage";
  EXPECT_NE(task.StatusText().find("Escape cancels"), std::string::npos) << task.StatusText();
  // Escape cancels: nothing is published for this document, and nothing is waited for
  engine::KeyInput escape;
  escape.pressed = {engine::keys::kEscape};
  task.Keys(escape, 0.0);
  EXPECT_FALSE(task.Learning());
  EXPECT_EQ(task.ExpectValue("learning"), "cancelled");
  EXPECT_TRUE(task.WaitForBackground(60.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(task.Ready(), nullptr) << "a cancelled job publishes nothing";
  // the flip, learned on the worker: the result comes from another thread
  ASSERT_TRUE(task.OpenPreset("flip"));
  ASSERT_TRUE(task.WaitForBackground(120.0));
  ASSERT_NE(task.Ready(), nullptr);
  EXPECT_NE(task.LearningThread(), std::thread::id{});
  EXPECT_NE(task.LearningThread(), std::this_thread::get_id());
  EXPECT_EQ(task.ExpectValue("learning"), "ready");
  EXPECT_NE(task.MakeEnvironment(), nullptr);
}

}  // namespace
}  // namespace apprentice::tasks::helicopter
