// The parking-lot session without a window (gui/sessions/parking_session.h): edits and undo,
// files, validation messages, driving from synthetic keys, collisions, and a short learning run
// whose published behaviours DrawLearned finds for every record.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stop_token>

#include "gui/learning.h"
#include "gui/platform/keys.h"
#include "tasks/parking_lot/session.h"

namespace apprentice::gui {
namespace {

namespace fs = std::filesystem;
using tasks::parking::ParkingTask;
using namespace tasks::parking;
using engine::KeyInput;
using tasks::CommandPaths;

std::string LotText(const pk::Lot& lot) { return pk::LotToJson(lot).dump(); }

std::string TempDir() {
  const fs::path dir = fs::temp_directory_path() / ("parking-session-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir.string();
}

void Click(ParkingTask& s, double x, double y, KeyInput keys = {}) {
  const engine::Vec2 p{static_cast<float>(x), static_cast<float>(y)};
  s.PointerDown(p, keys);
  s.PointerUp(p, keys);
}

void Drag(ParkingTask& s, double x0, double y0, double x1, double y1) {
  s.PointerDown({static_cast<float>(x0), static_cast<float>(y0)}, {});
  for (int i = 1; i <= 4; ++i)
    s.PointerDrag({static_cast<float>(x0 + (x1 - x0) * i / 4), static_cast<float>(y0 + (y1 - y0) * i / 4)}, {});
  s.PointerUp({static_cast<float>(x1), static_cast<float>(y1)}, {});
}

// drives for `seconds` at 60 frames a second with the given keys held
void DriveFor(ParkingTask& s, double seconds, KeyInput keys) {
  const int frames = static_cast<int>(std::lround(seconds * 60));
  for (int i = 0; i < frames; ++i) {
    s.Keys(keys, 1.0 / 60);
    keys.pressed.clear();
    s.Tick(1.0 / 60);
  }
}

const learners::LearnerInfo& Learner(const ParkingTask& s, const std::string& id) {
  static std::vector<learners::LearnerInfo> catalog;
  catalog = s.Learners();
  for (const auto& info : catalog)
    if (info.id == id) return info;
  ADD_FAILURE() << "no learner " << id;
  return catalog.front();
}

TEST(ParkingSession, EditsAndUndoRedoRestoreTheExactLot) {
  ParkingTask s;
  const std::string original = LotText(s.lot());
  const size_t obstacles = s.lot().obstacles.size();
  EXPECT_FALSE(s.Dirty());

  s.SetTool(ParkingTask::Tool::kCar);
  Click(s, 20.2, 20.9);  // snapped to (20, 21)
  ASSERT_EQ(s.lot().obstacles.size(), obstacles + 1);
  EXPECT_DOUBLE_EQ(s.lot().obstacles.back().box.center.x(), 20.0);
  EXPECT_DOUBLE_EQ(s.lot().obstacles.back().box.center.y(), 21.0);
  EXPECT_TRUE(s.Dirty());
  ASSERT_TRUE(s.RotateSelection(15).ok());
  s.SetTool(ParkingTask::Tool::kSelect);
  Drag(s, 20, 21, 23, 22);  // moves the new car by (3, 1)
  EXPECT_DOUBLE_EQ(s.lot().obstacles.back().box.center.x(), 23.0);
  EXPECT_DOUBLE_EQ(s.lot().obstacles.back().box.center.y(), 22.0);
  ASSERT_TRUE(s.DuplicateSelection().ok());
  ASSERT_TRUE(s.DeleteSelection().ok());
  s.SetTool(ParkingTask::Tool::kLane);
  Drag(s, 5, 20, 15, 20);
  EXPECT_EQ(s.lot().lanes.back().to.x(), 15.0);
  const std::string edited = LotText(s.lot());

  int undone = 0;
  while (s.CanUndo()) {
    ASSERT_TRUE(s.Undo());
    ++undone;
  }
  EXPECT_EQ(undone, 6);  // car, rotate, move, duplicate, delete, lane
  EXPECT_EQ(LotText(s.lot()), original);
  EXPECT_FALSE(s.Dirty());
  while (s.CanRedo()) ASSERT_TRUE(s.Redo());
  EXPECT_EQ(LotText(s.lot()), edited);
  EXPECT_TRUE(s.Dirty());
}

// DrawWithCache (engine/cached_layer.h): the lot's shapes in one cached layer, the same list while
// nothing changes, a new one after each edit (a drag too, mid-gesture) and after undo; together with
// the rest they are exactly what Draw draws.
TEST(ParkingSession, TheCachedLotLayerIsANewListOnlyAfterAChange) {
  ParkingTask s;
  const auto draw_cached = [&](engine::DrawList* out) {
    std::vector<engine::CachedLayer> cached;
    s.DrawWithCache(&cached, out);
    EXPECT_EQ(cached.size(), 1u);
    return cached.empty() ? engine::CachedLayer{} : cached[0];
  };
  engine::DrawList direct, rest;
  s.Draw(&direct);
  const engine::CachedLayer first = draw_cached(&rest);
  ASSERT_TRUE(first.list);
  EXPECT_EQ(first.list->polygons.size() + rest.polygons.size(), direct.polygons.size());
  EXPECT_EQ(first.list->segments.size() + rest.segments.size(), direct.segments.size());
  EXPECT_EQ(first.list->polylines.size() + rest.polylines.size(), direct.polylines.size());
  EXPECT_TRUE(first.list->texts.empty());  // the goals' names stay over the cars
  EXPECT_EQ(rest.texts.size(), direct.texts.size());
  engine::DrawList ignored;
  s.Hover(engine::Vec2{10, 10});
  s.Tick(0.1);
  EXPECT_EQ(draw_cached(&ignored).list, first.list);  // no change: the same list, the texture stays

  s.SetTool(ParkingTask::Tool::kCar);
  s.PointerDown({20, 21}, {});
  const engine::CachedLayer added = draw_cached(&ignored);
  EXPECT_NE(added.list, first.list);
  EXPECT_NE(added.version, first.version);
  EXPECT_EQ(added.list->polygons.size(), first.list->polygons.size() + 1);  // the new car's body
  s.PointerDrag({23, 22}, {});  // the drag moves it before the gesture is committed
  const engine::CachedLayer dragged = draw_cached(&ignored);
  EXPECT_NE(dragged.list, added.list);
  s.PointerUp({23, 22}, {});
  ASSERT_TRUE(s.Undo());
  const engine::CachedLayer undone = draw_cached(&ignored);
  EXPECT_NE(undone.list, dragged.list);
  EXPECT_EQ(undone.list->polygons.size(), first.list->polygons.size());
}

TEST(ParkingSession, DeletingAGoalTakesItsDemonstrationsAndRenumbersTheRest) {
  ParkingTask s;
  ASSERT_TRUE(s.ChooseStyle("nice").ok());
  ASSERT_EQ(s.demos().size(), 2u);
  ASSERT_EQ(s.demos()[1].goal, 1);
  s.Select({ParkingTask::Selection::Kind::kGoal, 0});
  ASSERT_TRUE(s.DeleteSelection().ok());
  ASSERT_EQ(s.lot().goals.size(), 1u);
  ASSERT_EQ(s.demos().size(), 1u);
  EXPECT_EQ(s.demos()[0].goal, 0);  // was goal 1
  EXPECT_TRUE(s.Validity().ok());
  ASSERT_TRUE(s.Undo());
  EXPECT_EQ(s.lot().goals.size(), 2u);
  EXPECT_EQ(s.demos().size(), 2u);
  // Shift turns snapping off
  KeyInput shift;
  shift.shift = true;
  s.SetTool(ParkingTask::Tool::kCar);
  Click(s, 20.3, 21.2, shift);
  EXPECT_NEAR(s.lot().obstacles.back().box.center.x(), 20.3, 1e-6);
}

TEST(ParkingSession, SaveAndOpenRoundTripTheLotAndTheDemonstrations) {
  ParkingTask s;
  s.SetTool(ParkingTask::Tool::kCar);
  Click(s, 30, 20);
  ASSERT_TRUE(s.ChooseStyle("reverse").ok());
  const std::string dir = TempDir();
  ASSERT_TRUE(s.Save(dir + "/lot.json").ok());
  ASSERT_TRUE(s.SaveDemonstrations(dir + "/demos.json").ok());
  EXPECT_FALSE(s.Dirty());
  const std::string lot = LotText(s.lot());
  const auto demos = s.demos();

  ParkingTask t;
  ASSERT_TRUE(t.Open(dir + "/lot.json").ok());
  EXPECT_EQ(LotText(t.lot()), lot);
  ASSERT_TRUE(t.OpenDemonstrations(dir + "/demos.json").ok());
  ASSERT_EQ(t.demos().size(), demos.size());
  for (size_t i = 0; i < demos.size(); ++i) {
    ASSERT_EQ(t.demos()[i].samples.size(), demos[i].samples.size());
    EXPECT_EQ(pk::HashDemonstration(t.demos()[i]), pk::HashDemonstration(demos[i]));
  }
  EXPECT_FALSE(t.Dirty());
  // demonstrations that leave the lot: a clear error, and nothing is lost
  ASSERT_TRUE(t.OpenPreset("test-aisle").ok());
  const Status bad = t.OpenDemonstrations(dir + "/demos.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("leaves the lot"), std::string::npos) << bad.error().message;
  EXPECT_TRUE(t.demos().empty());
  EXPECT_EQ(t.lot().name, "test-aisle");
}

TEST(ParkingSession, ValidationMessagesOfAGoalInAnObstacleAndAnEmptyLot) {
  ParkingTask s;
  ASSERT_TRUE(s.Validity().ok());
  // a goal spot dropped on the first parked car
  const pk::Vec2 car = s.lot().obstacles[0].box.center;
  s.SetTool(ParkingTask::Tool::kGoal);
  Click(s, car.x(), car.y());
  ASSERT_FALSE(s.Validity().ok());
  EXPECT_EQ(s.Validity().error().message, s.lot().Validate().error().message);
  EXPECT_NE(s.Validity().error().message.find("inside obstacle"), std::string::npos) << s.Validity().error().message;
  EXPECT_NE(s.StatusText().find("inside obstacle"), std::string::npos);
  // and the session refuses to learn or drive there, saying why
  ASSERT_TRUE(s.ChooseStyle("nice").ok());
  const Result<BuiltRun> run = s.BuildRun(Learner(s, "projection"), {});
  ASSERT_FALSE(run.ok());
  EXPECT_NE(run.error().message.find("inside obstacle"), std::string::npos);
  EXPECT_FALSE(s.BeginDrive().ok());
  ASSERT_TRUE(s.Undo());  // the style
  ASSERT_TRUE(s.Undo());  // the goal
  EXPECT_TRUE(s.Validity().ok());

  // an empty lot is refused when opened, and the current lot stays
  const std::string path = TempDir() + "/empty.json";
  engine::Json j = pk::LotToJson(s.lot());
  j["lot"]["boundary"] = engine::Json::array({engine::Json::array({0, 0}), engine::Json::array({10, 0})});
  std::ofstream(path) << j.dump();
  const Status opened = s.Open(path);
  ASSERT_FALSE(opened.ok());
  EXPECT_NE(opened.error().message.find("empty"), std::string::npos) << opened.error().message;
  EXPECT_EQ(s.lot().name, "training");
}

TEST(ParkingSession, DrivingForwardRecordsAtTenHertz) {
  ParkingTask s;
  const pk::Pose start = s.lot().start;
  ASSERT_TRUE(s.BeginDrive().ok());
  KeyInput up;
  up.up = true;
  DriveFor(s, 1.0, up);
  const auto& d = s.drive()->demo;
  ASSERT_EQ(d.samples.size(), 11u);  // t = 0, 0.1, …, 1.0
  for (size_t i = 0; i < d.samples.size(); ++i) EXPECT_NEAR(d.samples[i].t, 0.1 * static_cast<double>(i), 1e-9);
  EXPECT_GT(s.drive()->sim->pose().x, start.x + 0.5);  // east, the start's heading
  EXPECT_NEAR(s.drive()->sim->pose().y, start.y, 0.05);
  EXPECT_GT(s.DriveFeatures()[pk::kLength], 0.0);
  // R: reverse gear; the throttle then pushes backwards
  KeyInput r;
  r.pressed = {'R'};
  s.Keys(r, 1.0 / 60);
  EXPECT_TRUE(s.drive()->controls.reverse);
  KeyInput enter;
  enter.pressed = {keys::kEnter};
  s.Keys(enter, 1.0 / 60);
  EXPECT_FALSE(s.driving());
  ASSERT_EQ(s.demos().size(), 1u);
  EXPECT_FALSE(s.demos()[0].Collided());
  EXPECT_TRUE(s.CanUndo());
  ASSERT_TRUE(s.Undo());
  EXPECT_TRUE(s.demos().empty());
}

TEST(ParkingSession, ACollisionIsFlaggedOrDiscarded) {
  for (bool keep : {true, false}) {
    ParkingTask s;
    ASSERT_TRUE(s.BeginDrive().ok());
    KeyInput up;
    up.up = true;
    DriveFor(s, 8.0, up);  // 18 m east to the boundary at 6 m/s at most
    EXPECT_TRUE(s.drive()->sim->ever_collided());
    ASSERT_TRUE(s.EndDrive().ok());
    ASSERT_TRUE(s.awaiting_keep());
    if (keep) {
      ASSERT_TRUE(s.KeepDrive().ok());
      ASSERT_EQ(s.demos().size(), 1u);
      EXPECT_TRUE(s.demos()[0].Collided());
    } else {
      s.DiscardDrive();
      EXPECT_TRUE(s.demos().empty());
    }
    EXPECT_FALSE(s.driving());
  }
}

TEST(ParkingSession, LearningWithoutDemonstrationsSaysWhatToDo) {
  ParkingTask s;
  const Result<BuiltRun> run = s.BuildRun(Learner(s, "projection"), {});
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.error().message, "no demonstrations to learn from: drive one (Demos tab) or load a style");
}

TEST(ParkingSession, AWalledInGoalIsReportedBeforeLearning) {
  ParkingTask s;
  ASSERT_TRUE(s.ChooseStyle("nice").ok());
  // a parked car across the mouth of north-6 (between the row's cars at x = 19.0 and 24.6)
  s.SetTool(ParkingTask::Tool::kCar);
  Click(s, 21.8, 23.5);
  ASSERT_TRUE(s.RotateSelection(-90).ok());
  ASSERT_TRUE(s.Validity().ok()) << s.Validity().error().message;
  const Result<BuiltRun> run = s.BuildRun(Learner(s, "projection"), {});
  ASSERT_FALSE(run.ok());
  EXPECT_NE(run.error().message.find("goal 1 \"north-6\" cannot be reached from the start"), std::string::npos)
      << run.error().message;
}

TEST(ParkingSession, LearnersAreTheNonTabularOnesAndMmp) {
  ParkingTask s;
  std::vector<std::string> ids;
  for (const auto& info : s.Learners()) ids.push_back(info.id);
  // then behavioural cloning and the DAgger family, which drive the lot's Environment
  EXPECT_EQ(ids, (std::vector<std::string>{"projection", "max-margin", "mmp", "bc", "dagger", "hg-dagger",
                                           "ensemble-dagger", "safe-dagger", "thrifty-dagger"}));
}

TEST(ParkingSession, FindRecordBehaviourMatchesMuThenWeights) {
  auto make = [](ParkingBehaviour::Kind kind, Eigen::VectorXd w, Eigen::VectorXd mu) {
    auto b = std::make_shared<ParkingBehaviour>();
    b->kind = kind;
    b->weights = std::move(w);
    b->planned.mu = std::move(mu);
    return ParkingBehaviourPtr(b);
  };
  const Eigen::VectorXd mu1 = Eigen::VectorXd::Constant(8, 0.1), mu2 = Eigen::VectorXd::Constant(8, 0.2);
  const Eigen::VectorXd w1 = -Eigen::VectorXd::Ones(8), w2 = -2 * Eigen::VectorXd::Ones(8);
  const std::vector<ParkingBehaviourPtr> all = {make(ParkingBehaviour::Kind::kRandom, {}, mu1),
                                                make(ParkingBehaviour::Kind::kSolve, w1, mu2),
                                                make(ParkingBehaviour::Kind::kSolve, w2, mu2)};
  learners::IterationRecord r;
  r.weights = Eigen::VectorXd::Zero(8);
  r.mu = mu1;
  EXPECT_EQ(FindRecordBehaviour(all, r, mu1), all[0]);  // π(0): by μ
  r.weights = w2;
  r.mu = mu2;
  EXPECT_EQ(FindRecordBehaviour(all, r, mu1), all[2]);  // the same μ twice: the weights decide
  r.mu = Eigen::VectorXd();
  EXPECT_EQ(FindRecordBehaviour(all, r, mu2), all[1]);  // nothing planned: the closest to μ_E
  r.mu = Eigen::VectorXd::Constant(8, 0.3);
  EXPECT_EQ(FindRecordBehaviour(all, r, mu1), nullptr);
}

TEST(ParkingSession, AShortLearningRunPublishesWhatDrawLearnedDraws) {
  ParkingTask s;
  ASSERT_TRUE(s.ChooseStyle("reverse").ok());
  learners::ParamValues params{{"iterations", 2}};
  Result<BuiltRun> built = s.BuildRun(Learner(s, "projection"), params);
  ASSERT_TRUE(built.ok()) << built.error().message;
  LearnerRun& run = *built->run;
  EXPECT_EQ(run.document_version, s.DocumentVersion());
  EXPECT_EQ(run.mu_expert.size(), pk::kNumFeatures);
  std::stop_source stop;
  std::vector<RecordPtr> records;
  while (!built->learner->Done()) {  // the learner thread's loop, here on the test's thread
    auto rec = built->learner->Step(stop.get_token());
    ASSERT_TRUE(rec.ok()) << rec.error().message;
    records.push_back(*rec);
  }
  ASSERT_EQ(records.size(), 3u);  // π(0) and two iterations
  for (const RecordPtr& r : records) {
    ParkingBehaviourPtr b = s.RecordBehaviour(run, *r);
    ASSERT_TRUE(b) << "iteration " << r->iteration;
    EXPECT_TRUE((b->planned.mu.array() == r->mu.array()).all());
    ASSERT_EQ(b->planned.plans.size(), s.lot().goals.size());
    engine::DrawList out;
    s.DrawLearned(run, r, &out);
    EXPECT_GE(out.polylines.size(), s.lot().goals.size()) << "iteration " << r->iteration;
  }
  // then the learned cost plans another lot, off the UI thread
  ASSERT_TRUE(s.HasLearnedCost());
  ASSERT_TRUE(s.OpenPreset("test-behind").ok());
  ASSERT_TRUE(s.PlanLearned().ok());
  EXPECT_TRUE(s.planning());
  ASSERT_TRUE(s.WaitPlan(60).ok());
  ASSERT_TRUE(s.learned_plan().has_value());
  ASSERT_TRUE(s.learned_plan()->result.ok());
  EXPECT_EQ(s.learned_plan()->result->plans.size(), s.lot().goals.size());
  EXPECT_TRUE(s.LearnedPlanCurrent());
  const engine::Json report = s.Report();
  EXPECT_EQ(report["lot"], "test-behind");
  EXPECT_TRUE(report.contains("learned_plan"));
}

TEST(ParkingSession, TheSceneReadsPublishedPlansWhileTheLearnerThreadPlans) {
  ParkingTask s;
  ASSERT_TRUE(s.ChooseStyle("sloppy").ok());
  Result<BuiltRun> built = s.BuildRun(Learner(s, "max-margin"), {{"iterations", 2}});
  ASSERT_TRUE(built.ok()) << built.error().message;
  Learning L;
  L.Start(std::move(built->run), std::move(built->learner), false);
  // what the scene does every frame while the run goes on: read the newest snapshot, draw its records
  for (int frame = 0; frame < 20000 && L.IterationsDone() < 2; ++frame) {
    L.Update();
    for (const RecordPtr& r : L.records()) {
      engine::DrawList out;
      s.DrawLearned(*L.run(), r, &out);
    }
  }
  ASSERT_TRUE(L.WaitFinished(60).ok());
  L.Update();
  ASSERT_EQ(L.records().size(), 3u);
  for (const RecordPtr& r : L.records()) EXPECT_TRUE(s.RecordBehaviour(*L.run(), *r)) << "iteration " << r->iteration;
}

TEST(ParkingSession, ScriptCommandsAndExpectations) {
  ParkingTask s;
  const CommandPaths paths{[](const std::string& p) { return p; }, [](const std::string& p) { return TempDir() + "/" + p; }};
  auto run = [&](std::vector<std::string> w) { return *s.Command(w, paths); };
  EXPECT_FALSE(s.Command({"open", "preset", "x"}, paths).has_value());  // not a parking command
  EXPECT_TRUE(run({"parking", "tool", "car"}).ok());
  EXPECT_EQ(s.tool(), ParkingTask::Tool::kCar);
  EXPECT_FALSE(run({"parking", "tool", "spanner"}).ok());
  EXPECT_TRUE(run({"parking", "style", "nice"}).ok());
  EXPECT_TRUE(run({"parking", "expect", "demos", "2"}).ok());
  EXPECT_FALSE(run({"parking", "expect", "demos", "3"}).ok());
  EXPECT_TRUE(run({"parking", "expect", "valid", "true"}).ok());
  EXPECT_TRUE(run({"parking", "replay", "2.5"}).ok());
  EXPECT_DOUBLE_EQ(s.replay_time(), 2.5);
  EXPECT_TRUE(run({"parking", "drive", "begin"}).ok());
  EXPECT_TRUE(run({"parking", "expect", "driving", "true"}).ok());
  EXPECT_TRUE(run({"parking", "drive", "cancel"}).ok());
  EXPECT_TRUE(run({"parking", "select", "obstacle", "1"}).ok());
  EXPECT_TRUE(run({"parking", "rotate", "15"}).ok());
  EXPECT_TRUE(run({"parking", "save", "lot", "script-lot.json"}).ok());
  EXPECT_TRUE(fs::exists(TempDir() + "/script-lot.json"));
  EXPECT_FALSE(run({"parking", "style", "tidy"}).ok());
  EXPECT_FALSE(run({"parking", "frobnicate"}).ok());
}

}  // namespace
}  // namespace apprentice::gui

namespace apprentice::gui {
namespace {

// issue 20, "Driving": ↑ starts a drive without the Edit tab's button, and the clock waits for the car
TEST(ParkingSession, AnArrowStartsADriveAndTheClockWaitsForTheCar) {
  ParkingTask s;
  ASSERT_FALSE(s.driving());
  engine::KeyInput press_up;
  press_up.pressed = {engine::keys::kUp};
  s.Keys(press_up, 1.0 / 60);
  ASSERT_TRUE(s.driving());
  DriveFor(s, 2.0, {});  // standing at the start, no key held
  EXPECT_EQ(s.drive()->sim->time(), 0.0);
  EXPECT_EQ(s.drive()->demo.samples.size(), 1u);
  engine::KeyInput up;
  up.up = true;
  DriveFor(s, 0.5, up);
  EXPECT_NEAR(s.drive()->sim->time(), 0.5, 0.02);
}

}  // namespace
}  // namespace apprentice::gui
