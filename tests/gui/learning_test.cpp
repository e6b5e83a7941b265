// The workbench's learning session (gui/learning.h) without GL: the UI shows a new iteration on
// the very next frame after the learner publishes it, the timeline follows or stays, the run is
// refused without demonstrations and goes stale when the document changes, Teach steps one
// iteration at a time with an explanation (autosave and recovery: autosave_test.cpp).

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "engine/learners/results_io.h"
#include "tasks/gridworld/learning.h"
#include "gui/learning.h"
#include "gui/workspace.h"
#include "tests/gui/gridworld_of.h"

namespace apprentice::gui {
namespace {

namespace fs = std::filesystem;
namespace ln = learners;

// Publishes iteration i with weights (i, −i, 0.5, 1) until `n` iterations are done.
class StubLearner final : public ln::Learner {
 public:
  StubLearner(int k, int n, int step_ms = 0) : k_(k), n_(n), step_ms_(step_ms) {}
  std::string Name() const override { return "stub"; }
  Result<std::shared_ptr<const ln::IterationRecord>> Step(std::stop_token) override {
    if (step_ms_ > 0) std::this_thread::sleep_for(std::chrono::milliseconds(step_ms_));
    auto r = std::make_shared<ln::IterationRecord>();
    r->iteration = static_cast<int>(history_.size());
    r->weights = Eigen::VectorXd::Constant(k_, 0.5);
    r->weights[0] = r->iteration;
    r->weights[1] = -r->iteration;
    r->objective_name = "stub";
    r->objective = 1.0 / (1 + r->iteration);
    history_.push_back(r);
    return std::shared_ptr<const ln::IterationRecord>(r);
  }
  bool Done() const override { return static_cast<int>(history_.size()) >= n_; }
  const std::vector<std::shared_ptr<const ln::IterationRecord>>& History() const override { return history_; }
  ln::LearnedResult Learned() const override {
    ln::LearnedResult out;
    out.weights = history_.empty() ? Eigen::VectorXd::Zero(k_) : history_.back()->weights;
    return out;
  }

 private:
  int k_, n_, step_ms_;
  std::vector<std::shared_ptr<const ln::IterationRecord>> history_;
};

// frames until the run holds `n` records and is not running (or 30 s pass)
void FramesUntil(Workspace& ws, size_t n) {
  Learning& L = ws.learning();
  for (int i = 0; i < 300; ++i) {
    ws.Update();
    if (L.records().size() >= n && L.state() != ln::RunnerState::kRunning) return;
    L.WaitForNewer(L.version(), 0.1);
  }
}

TEST(Learning, TheNextFrameShowsTheIterationTheLearnerJustPublished) {
  Workspace ws;
  const int k = static_cast<int>(Grid(ws).feature_names().size());
  ASSERT_EQ(k, 4);
  auto run = std::make_unique<LearnerRun>();
  run->learner_id = "stub";
  run->feature_names = Grid(ws).feature_names();
  run->mu_expert = Eigen::VectorXd::Zero(k);
  run->budget = 6;
  run->document_version = ws.document_version();
  Learning& L = ws.learning();
  L.Start(std::move(run), std::make_unique<StubLearner>(k, 6), /*paused=*/true);
  for (int i = 0; i < 6; ++i) {
    const int64_t before = L.version();
    L.run()->runner->StepOnce();
    const auto published = L.WaitForNewer(before, 10.0);
    ASSERT_GT(published->version, before) << "the stub did not publish";
    ws.Update();  // the very next frame
    EXPECT_EQ(L.version(), published->version);
    ASSERT_EQ(L.records().size(), static_cast<size_t>(i + 1));
    EXPECT_EQ(L.selected(), i);  // the timeline follows the newest iteration
    // and the scene follows the timeline: the what-if weights are the learned ones
    ASSERT_EQ(Grid(ws).weights().size(), k);
    EXPECT_EQ(Grid(ws).weights()[0], i);
    EXPECT_EQ(Grid(ws).weights()[1], -i);
  }
  // the stub is done after its 6th iteration: that publish already says "finished"
  EXPECT_EQ(L.state(), ln::RunnerState::kFinished);
  // revisiting an iteration moves the scene back to its weights
  L.Select(2);
  ws.Update();
  EXPECT_EQ(Grid(ws).weights()[0], 2);
  // a hand-set what-if weight takes the scene back from the learner
  Grid(ws).SetWeightAt(0, 7.0);
  EXPECT_FALSE(L.scene_follows());
  L.Select(4);
  ws.Update();
  EXPECT_EQ(Grid(ws).weights()[0], 7.0);
}

// The interactive window draws every frame only while something moves, a few times a second
// while a learner iterates, and waits for input otherwise (App::IdleWait reads this pace)
TEST(Learning, TheWindowDrawsEveryFrameOnlyWhileSomethingMoves) {
  Workspace ws;
  EXPECT_EQ(ws.FramePace(), Workspace::Pace::kIdle);
  ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
  Grid(ws).SelectDemo(0);
  Grid(ws).SetPlaying(true);  // the demonstration's replay moves the agent every frame
  ASSERT_TRUE(Grid(ws).playing());
  EXPECT_EQ(ws.FramePace(), Workspace::Pace::kEveryFrame);
  Grid(ws).SetPlaying(false);
  EXPECT_EQ(ws.FramePace(), Workspace::Pace::kIdle);

  const int k = static_cast<int>(Grid(ws).feature_names().size());
  auto run = std::make_unique<LearnerRun>();
  run->learner_id = "stub";
  run->feature_names = Grid(ws).feature_names();
  run->mu_expert = Eigen::VectorXd::Zero(k);
  run->budget = 1000;
  run->document_version = ws.document_version();
  Learning& L = ws.learning();
  L.Start(std::move(run), std::make_unique<StubLearner>(k, 1000, /*step_ms=*/20), /*paused=*/true);
  ws.Update();
  EXPECT_EQ(ws.FramePace(), Workspace::Pace::kIdle);  // a paused run publishes nothing
  L.run()->runner->Resume();
  L.WaitForNewer(L.version(), 10.0);
  ws.Update();
  ASSERT_EQ(L.state(), ln::RunnerState::kRunning);  // 1,000 iterations of 20 ms: still going
  EXPECT_EQ(ws.FramePace(), Workspace::Pace::kWhileLearning);
  L.run()->runner->Stop();
  FramesUntil(ws, 1);
  EXPECT_EQ(ws.FramePace(), Workspace::Pace::kIdle);
}

TEST(Learning, AConvergedMixtureShowsItsClosestPolicyAndItsWeightsNotWZero) {
  // one expert demonstration: projection reaches μ_E, so the iteration where it stops has w ≈ 0
  // (round-off) and plans nothing; the scene must show the learner's answer instead: the policy
  // of its mixture closest to μ_E and the weights it was planned under
  Workspace ws;
  ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
  ASSERT_TRUE(ws.LearnIterations(30, 60.0).ok());
  Learning& L = ws.learning();
  ASSERT_EQ(L.state(), ln::RunnerState::kFinished);
  const RecordPtr stop = L.SelectedRecord();
  ASSERT_TRUE(stop->converged);
  ASSERT_EQ(stop->mu.size(), 0) << "the stop iteration plans nothing";
  ASSERT_LT(stop->weights.cwiseAbs().maxCoeff(), 1e-12) << stop->weights.transpose();
  // the representative, found independently: argmin_j ‖μ_E − μ(π_j)‖ over the planned records
  const auto& recs = L.records();
  int closest = -1;
  double best = INFINITY;
  for (size_t j = 1; j < recs.size(); ++j) {
    if (recs[j]->mu.size() == 0) continue;
    const double d = (L.run()->mu_expert - recs[j]->mu).norm();
    if (d < best) best = d, closest = static_cast<int>(j);
  }
  ASSERT_GT(closest, 0);
  const RecordPtr shown = L.SceneRecord();
  ASSERT_TRUE(shown);
  EXPECT_EQ(shown->iteration, closest);
  EXPECT_GT(shown->weights.cwiseAbs().maxCoeff(), 1e-3) << "never w ≈ 0 as the answer";
  ws.Update();
  EXPECT_EQ(Grid(ws).weights(), shown->weights);  // the reward heatmap and the arrows
  EXPECT_EQ(Grid(ws).WeightsSource(), "the weights of iteration " + std::to_string(closest));
  const std::string note = L.SceneNote();
  EXPECT_NE(note.find("Converged in iteration " + std::to_string(stop->iteration)), std::string::npos) << note;
  EXPECT_NE(note.find("π(" + std::to_string(closest) + "), closest to μ_E"), std::string::npos) << note;
  // an iteration that planned shows its own weights, with no note
  L.Select(closest);
  EXPECT_EQ(L.SceneRecord(), L.SelectedRecord());
  EXPECT_EQ(L.SceneNote(), "");
}

TEST(Learning, APaceMakesOneIterationPerPeriodOfTheFrameClock) {
  // 2 iterations per second: Run makes the first at once, the next only once 0.5 s of frame time
  // has passed, whatever the learner could do meanwhile; Pause stops the playing
  Workspace ws;
  ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
  Learning& L = ws.learning();
  ASSERT_TRUE(L.SelectLearner("maxent").ok());  // it does not converge within these iterations
  ASSERT_TRUE(L.SetParam("iterations", 30).ok());
  L.SetPace(2.0);
  ASSERT_TRUE(ws.LearnRun().ok());
  ASSERT_TRUE(L.playing());
  auto settle = [&] {  // the iteration asked for is published, and no other is on the way
    for (int i = 0; i < 100 && L.state() == ln::RunnerState::kRunning; ++i) L.WaitForNewer(L.version(), 0.05);
    L.WaitForNewer(L.version(), 0.1);
    ws.Update();
  };
  settle();
  ASSERT_EQ(L.records().size(), 1u);
  ws.Tick(0.3f);
  settle();
  EXPECT_EQ(L.records().size(), 1u) << "0.3 s is less than one period";
  ws.Tick(0.3f);
  settle();
  EXPECT_EQ(L.records().size(), 2u) << "0.6 s: the second iteration";
  for (int i = 0; i < 4; ++i) ws.Tick(0.5f), settle();
  EXPECT_EQ(L.records().size(), 6u);
  L.Pause();
  EXPECT_FALSE(L.playing());
  for (int i = 0; i < 4; ++i) ws.Tick(0.5f), settle();
  EXPECT_EQ(L.records().size(), 6u) << "paused";
  // Teach's auto-play steps too (at 1 per second without a pace)
  L.SetPace(0.0);
  L.SetTeach(true);
  ASSERT_TRUE(ws.LearnAutoPlay(true).ok());
  settle();
  EXPECT_EQ(L.records().size(), 7u);
  ws.Tick(0.6f);
  settle();
  EXPECT_EQ(L.records().size(), 7u);
  ws.Tick(0.6f);
  settle();
  EXPECT_EQ(L.records().size(), 8u);
}

TEST(Learning, RefusesWithoutDemonstrationsAndNamesAnEmptyOne) {
  Workspace ws;
  Status s = ws.LearnRun();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("no demonstrations"), std::string::npos) << s.error().message;
  EXPECT_FALSE(ws.learning().HasRun());
  Grid(ws).Edit("empty demo", [](gw::Document& d) { d.demos.trajectories.push_back({}); });
  s = ws.LearnRun();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("demonstration 1 is empty"), std::string::npos) << s.error().message;
  // a bad parameter is refused and the form keeps its value
  EXPECT_FALSE(ws.learning().SetParamText("epsilon", "-3").ok());
  EXPECT_EQ(ws.learning().params().at("epsilon"), 1e-3);
  EXPECT_FALSE(ws.learning().SetParamText("nope", "1").ok());
}

TEST(Learning, LearnsOnTheToyWorldAndGoesStaleWhenTheDocumentChanges) {
  Workspace ws;
  ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
  Learning& L = ws.learning();
  ASSERT_TRUE(L.SelectLearner("maxent").ok());  // 30 iterations: still going after 5
  ASSERT_TRUE(ws.LearnIterations(3, 60.0).ok());
  EXPECT_EQ(L.records().size(), 3u);
  EXPECT_EQ(L.state(), ln::RunnerState::kPaused);
  EXPECT_FALSE(L.Explanation().empty());
  // the timeline stays where the user put it while the run goes on
  L.Select(0);
  ASSERT_TRUE(ws.LearnIterations(2, 60.0).ok());
  // LearnIterations is a script's "learn N": it shows the newest again
  EXPECT_EQ(L.selected(), 4);
  L.Select(1);
  ws.Update();
  EXPECT_EQ(L.selected(), 1);
  EXPECT_FALSE(L.follows_newest());
  // an edit under the run pauses it and marks it stale; its records stay
  ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
  EXPECT_TRUE(L.stale());
  EXPECT_EQ(L.state(), ln::RunnerState::kPaused);
  EXPECT_EQ(L.records().size(), 5u);
  EXPECT_NE(L.StatusLine().find("stale"), std::string::npos);
  // Run starts afresh on the new document
  ASSERT_TRUE(ws.LearnIterations(1, 60.0).ok());
  EXPECT_FALSE(L.stale());
  EXPECT_EQ(L.records().size(), 1u);
  // opening another world is not a hand-set weight: the scene keeps following the learner
  ASSERT_TRUE(ws.OpenPreset("abbeel-ng-32").ok());
  EXPECT_TRUE(L.stale());
  EXPECT_TRUE(L.scene_follows());
  EXPECT_EQ(Grid(ws).WeightsSource(), "the what-if weights");  // the old run's weights do not fit this world
}

// Issue 20: a stray click in Teach staled the run, and Undo did not bring it back. The run is stale
// only while the document's content differs from the one it learned on (Task::ContentHash): Undo
// makes it current again, paused where it was, so Next step goes on; Reset forgets it and the scene
// shows the what-if weights again, not the old learned reward
TEST(Learning, UndoOfTheEditThatStaledARunMakesItCurrentAgainAndResetClearsTheScene) {
  Workspace ws;
  GridworldTask& grid = Grid(ws);
  ASSERT_TRUE(grid.AddExpertDemo().ok());
  const Eigen::VectorXd what_if = grid.weights();
  Learning& L = ws.learning();
  ASSERT_TRUE(L.SelectLearner("projection").ok());
  L.SetTeach(true);
  ASSERT_TRUE(ws.LearnIterations(3, 60.0).ok());
  ASSERT_EQ(L.records().size(), 3u);
  EXPECT_EQ(grid.WeightsSource(), "the weights of iteration 2");
  // a stray click with the brush paints a cell: the run is stale
  grid.SetTool(Tool::kBrush);
  grid.SetBrushTerrain((grid.world().TerrainAt({5, 5}) + 1) % static_cast<int>(grid.world().terrains.size()));
  grid.PointerDown({5, 5});
  grid.PointerUp({5, 5});
  ws.Update();
  ASSERT_TRUE(L.stale());
  // Undo: the document the run learned on, current again with its records and its scene
  ASSERT_TRUE(ws.Undo());
  ws.Update();
  EXPECT_FALSE(L.stale());
  EXPECT_EQ(L.run()->document_version, ws.document_version()) << "the scene draws the learned path of a current run";
  EXPECT_EQ(L.state(), ln::RunnerState::kPaused);
  EXPECT_EQ(L.records().size(), 3u);
  EXPECT_EQ(grid.WeightsSource(), "the weights of iteration 2");
  // Next step goes on from iteration 3 rather than starting afresh
  ASSERT_TRUE(ws.LearnIterations(1, 60.0).ok());
  ASSERT_EQ(L.records().size(), 4u);
  EXPECT_EQ(L.records().back()->iteration, 3);
  // Redo is the other document again; so is any different edit, and Undo twice does not count
  ASSERT_TRUE(ws.Redo());
  ws.Update();
  EXPECT_TRUE(L.stale());
  ASSERT_TRUE(ws.Undo());
  ws.Update();
  EXPECT_FALSE(L.stale());
  ASSERT_TRUE(grid.AddExpertDemo().ok());
  ws.Update();
  EXPECT_TRUE(L.stale());
  // Reset forgets the run: the scene shows the what-if weights it had before, not the learned reward
  L.Reset();
  ws.Update();
  EXPECT_EQ(grid.WeightsSource(), "the what-if weights");
  EXPECT_TRUE(grid.weights().isApprox(what_if)) << grid.weights().transpose() << " vs " << what_if.transpose();
}

TEST(Learning, TheLearnedPathFollowsTheTimeline) {
  Workspace ws;
  ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
  Learning& L = ws.learning();
  EXPECT_TRUE(L.SelectedPath().states.empty());  // no run yet
  ASSERT_TRUE(L.SelectLearner("projection").ok());
  ASSERT_TRUE(ws.LearnIterations(4, 60.0).ok());
  const gw::GridWorld& world = Grid(ws).world();
  ASSERT_EQ(L.records().size(), 4u);
  // Abbeel & Ng keep one policy per iteration: the path is that iteration's policy, π(k)
  for (int k = 0; k < 4; ++k) {
    L.Select(k);
    const LearnedPath& path = L.SelectedPath();
    EXPECT_EQ(path.policy_index, k);
    EXPECT_NE(path.policy.find("iteration " + std::to_string(k)), std::string::npos) << path.policy;
    ASSERT_FALSE(path.states.empty());
    EXPECT_EQ(world.CellOf(path.states.front()), gw::DefaultStart(world));
    const LearnedPath direct = gw::PolicyPath(world, L.run()->snapshot->learned.policies[static_cast<size_t>(k)].get(), k, "");
    EXPECT_EQ(path.states, direct.states);
  }
  // the expert's own demonstration is matched once the margin is small: the last policy reaches the goal
  ASSERT_TRUE(L.WaitFinished(60.0).ok());
  L.SelectLast();
  EXPECT_TRUE(L.SelectedPath().reaches_goal) << L.SelectedPath().policy;
  // the stopping iteration plans nothing: it shows the learned mixture's representative
  if (L.SelectedRecord()->mu.size() == 0) {
    EXPECT_NE(L.SelectedPath().policy.find("closest to"), std::string::npos) << L.SelectedPath().policy;
  }
  // MaxEnt keeps only its latest policy, and says so at a past iteration
  ASSERT_TRUE(L.SelectLearner("maxent").ok());
  ASSERT_TRUE(ws.LearnIterations(3, 60.0).ok());
  L.Select(0);
  EXPECT_NE(L.SelectedPath().policy.find("latest"), std::string::npos) << L.SelectedPath().policy;
  L.SelectLast();
  EXPECT_EQ(L.SelectedPath().policy_index, 0);
}

TEST(Learning, TeachRunsOneIterationAtATimeAndExplainsIt) {
  Workspace ws;
  ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
  Learning& L = ws.learning();
  for (const char* id : {"max-margin", "projection", "mwal", "mmp", "maxent", "maxcausalent"}) {
    SCOPED_TRACE(id);
    if (std::string(id) == "mwal") {
      // MWAL assumes more-is-better features: the toy world's terrains include costs, so it is
      // not offered there (and refused by name); the Abbeel & Ng world (w* >= 0) offers it
      EXPECT_FALSE(L.SelectLearner(id).ok());
      ASSERT_TRUE(ws.OpenPreset("abbeel-ng-32").ok());
      ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
    }
    ASSERT_TRUE(L.SelectLearner(id).ok());
    L.Reset();
    L.SetTeach(true);
    ASSERT_TRUE(ws.LearnRun().ok());  // Teach: Run = one step
    FramesUntil(ws, 1);
    EXPECT_EQ(L.records().size(), 1u);
    // one more step so Abbeel & Ng get past π(0)
    ASSERT_TRUE(ws.LearnRun().ok());
    FramesUntil(ws, 2);
    EXPECT_EQ(L.records().size(), 2u);
    EXPECT_EQ(L.state(), ln::RunnerState::kPaused);
    const std::string text = L.Explanation();
    const std::string key = std::string(id) == "max-margin" ? "QP"
                          : std::string(id) == "projection" ? "μ̄"
                          : std::string(id) == "mwal" ? "multiplicative"
                          : std::string(id) == "mmp" ? "loss-augmented"
                          : std::string(id) == "maxent" ? "μ_D − E[f]" : "μ_E − E[φ]";
    EXPECT_NE(text.find(key), std::string::npos) << text;
    // the scene's banner: "Iteration 1 · id: …" and the objective's change on a second line
    const std::string caption = L.TeachCaption();
    EXPECT_EQ(caption.rfind("Iteration 1 · " + std::string(id) + ": ", 0), 0u) << caption;
    EXPECT_NE(caption.find('\n'), std::string::npos) << caption;
    EXPECT_NE(caption.find(" → "), std::string::npos) << caption;
    if (std::string(id) == "mwal") {
      ASSERT_TRUE(ws.OpenPreset("toy-navigation").ok());
      ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
    }
  }
}

// A task's own learner (no id the workbench knows): Teach's words, the progress count and the
// defaults come from its catalog entry, not from its id
TEST(Learning, TeachWordsAndProgressComeFromTheCatalogEntry) {
  Workspace ws;
  const int k = static_cast<int>(Grid(ws).feature_names().size());
  Learning& L = ws.learning();
  // the gridworld offers every engine learner whose assumptions the toy world meets (not MWAL:
  // more-is-better does not hold for its cost features) and starts on the registry's preferred one
  EXPECT_EQ(L.catalog().size() + 1, ln::DefaultRegistry().All().size());
  EXPECT_EQ(L.Find("mwal"), nullptr);
  EXPECT_EQ(L.info().id, ln::DefaultRegistry().Preferred());
  ln::LearnerInfo mine;
  mine.id = "stub";
  mine.label = "Stub";
  mine.params = {{"iterations", "iterations", ln::ParamKind::kInt, 4, 1, 10, false, {}, "steps"}};
  mine.explain = [](const ln::IterationRecord& r, const ln::IterationRecord* prev, const std::vector<std::string>&,
                    const Eigen::VectorXd&) {
    return "stub step " + std::to_string(r.iteration) + (prev ? " after one" : " first");
  };
  mine.caption = [](const ln::IterationRecord& r, const ln::IterationRecord*) {
    return "stubbed " + std::to_string(r.iteration);
  };
  mine.random_first_iteration = true;
  ln::LearnerInfo plain = mine;
  plain.id = "plain";
  plain.explain = nullptr;
  plain.caption = nullptr;
  plain.random_first_iteration = false;
  L.SetCatalog({mine, plain});
  ASSERT_EQ(L.info().id, "stub");  // the first, since projection is not offered
  auto start = [&](const std::string& id) {
    auto run = std::make_unique<LearnerRun>();
    run->learner_id = id;
    run->feature_names = Grid(ws).feature_names();
    run->mu_expert = Eigen::VectorXd::Zero(k);
    run->budget = 4;
    run->document_version = ws.document_version();
    L.Start(std::move(run), std::make_unique<StubLearner>(k, 4), /*paused=*/true);
    for (int i = 0; i < 3; ++i) {
      const int64_t before = L.version();
      L.run()->runner->StepOnce();
      ASSERT_GT(L.WaitForNewer(before, 10.0)->version, before);
      ws.Update();
    }
  };
  start("stub");
  ASSERT_EQ(L.records().size(), 3u);
  EXPECT_EQ(L.Explanation(), "stub step 2 after one");
  EXPECT_EQ(L.TeachCaption().rfind("Iteration 2 · stub: stubbed 2\nstub ", 0), 0u) << L.TeachCaption();
  EXPECT_EQ(L.IterationsDone(), 2);  // record 0 is its π(0): the last record's number
  start("plain");
  EXPECT_EQ(L.IterationsDone(), 3);  // one per record
  EXPECT_EQ(L.Explanation().rfind("Iteration 2: stub = ", 0), 0u) << L.Explanation();  // the generic sentence
  EXPECT_EQ(L.TeachCaption().rfind("Iteration 2 · plain: one iteration\n", 0), 0u) << L.TeachCaption();
  // the engine learners keep today's banner through their entries
  const ln::IterationRecord& r = *L.records().back();
  EXPECT_EQ(CaptionIteration(*ln::FindLearner("mwal"), r, nullptr).rfind("Iteration 2 · mwal: multiplicative weight update", 0), 0u);
  EXPECT_NE(ExplainIteration(*ln::FindLearner("mmp"), r, nullptr, Grid(ws).feature_names(), Eigen::VectorXd::Zero(k))
                .find("one unit of loss for every cell off the demonstrations"),
            std::string::npos);
}

TEST(Learning, CompareRunsEachLearnerOnTheSameDemonstrations) {
  Workspace ws;
  ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
  Learning& L = ws.learning();
  ASSERT_TRUE(L.SetParam("iterations", 5).ok());  // the current learner (projection) keeps the form
  ASSERT_TRUE(ws.Compare({"projection", "maxent"}).ok());
  ASSERT_TRUE(L.WaitCompare(120.0).ok());
  ASSERT_EQ(L.compare().size(), 2u);
  for (const auto& run : L.compare()) {
    SCOPED_TRACE(run->learner_id);
    ASSERT_TRUE(run->snapshot);
    EXPECT_EQ(run->snapshot->state, ln::RunnerState::kFinished);
    EXPECT_EQ(run->mu_expert, L.compare()[0]->mu_expert);
  }
  EXPECT_LE(L.compare()[0]->snapshot->history.size(), 6u);
  // each finished run's learned path was computed once, from the start cell; reaches_goal says
  // whether it ends on the goal (projection's does: it matches the expert's μ_E; MaxEnt's, from
  // one demonstration and the default budget, need not — the two-demonstration toy scripts of
  // headless_test.cpp check that every learner's does)
  ws.Update();
  const gw::GridWorld& world = Grid(ws).world();
  ASSERT_TRUE(world.goal.has_value());
  for (const auto& run : L.compare()) {
    SCOPED_TRACE(run->learner_id);
    ASSERT_TRUE(run->path_done);
    ASSERT_GE(run->path.states.size(), 2u);
    EXPECT_EQ(world.CellOf(run->path.states.front()), gw::DefaultStart(world));
    EXPECT_EQ(run->path.reaches_goal, world.CellOf(run->path.states.back()) == *world.goal);
  }
  EXPECT_TRUE(L.compare()[0]->path.reaches_goal);
  // a mixture is shown by its closest single policy (projection), MaxEnt by its most likely actions
  EXPECT_NE(L.compare()[0]->path.policy.find("closest to μ_E"), std::string::npos) << L.compare()[0]->path.policy;
  EXPECT_NE(L.compare()[1]->path.policy.find("most likely"), std::string::npos) << L.compare()[1]->path.policy;
  EXPECT_FALSE(ws.Compare({"projection", "nope"}).ok());
}

TEST(Learning, SavesTheResultAndExportsTheIterations) {
  Workspace ws;
  const fs::path dir = fs::temp_directory_path() / ("apprentice_learning_files_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  Status s = ws.ExportIterations((dir / "none.csv").string());
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("run a learner first"), std::string::npos);
  ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
  ASSERT_TRUE(ws.LearnIterations(2, 60.0).ok());
  ASSERT_TRUE(ws.SaveLearningResult((dir / "r.json").string()).ok());
  auto run = ln::LoadLearningRun((dir / "r.json").string());
  ASSERT_TRUE(run.ok()) << run.error().message;
  EXPECT_EQ(run->algorithm, "projection");
  EXPECT_EQ(run->history.size(), 2u);
  EXPECT_EQ(run->feature_names, Grid(ws).feature_names());
  EXPECT_EQ(run->options["iterations"], 30);
  // CSV through learners::SaveIterationRecordsCsv: a header naming the iteration column, or (while
  // that is a placeholder) its error, passed on, with no file left behind
  const fs::path csv = dir / "it.csv";
  s = ws.ExportIterations(csv.string());
  if (s.ok()) {
    std::ifstream in(csv);
    std::string header;
    std::getline(in, header);
    EXPECT_EQ(header.rfind("iteration", 0), 0u) << header;
  } else {
    EXPECT_FALSE(s.error().message.empty());
    EXPECT_FALSE(fs::exists(csv));
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace apprentice::gui
