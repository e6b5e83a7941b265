// Autosave and crash recovery (gui/autosave.h) without GL: every visited task's work is autosaved
// through the Task hooks, the task shown or not; the parking lot's drive in progress and the
// terrain's labels being placed are kept; the generation before the newest survives a crash
// during a write; damaged autosaves are moved aside and reported, and never opened twice.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "gui/autosave.h"
#include "gui/workspace.h"
#include "tasks/parking_lot/session.h"
#include "tasks/terrain/session.h"
#include "tests/gui/gridworld_of.h"

namespace apprentice::gui {
namespace {

namespace fs = std::filesystem;
namespace pk = tasks::parking;
namespace tr = tasks::terrain;

constexpr int64_t kNow = 1800000000;  // the time a scan names moved-aside copies with

class Autosave : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("apprentice_autosave_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    old_ = std::getenv("XDG_STATE_HOME") ? std::getenv("XDG_STATE_HOME") : "";
    setenv("XDG_STATE_HOME", root_.c_str(), 1);
    dir_ = DefaultRecoveryDir();
  }
  void TearDown() override {
    if (old_.empty()) unsetenv("XDG_STATE_HOME");
    else setenv("XDG_STATE_HOME", old_.c_str(), 1);
    fs::remove_all(root_);
  }
  // the recovery of task `id` a start would offer (null when none)
  std::unique_ptr<tasks::Task> Found(const std::string& id, RecoveryScan* scan_out = nullptr) {
    RecoveryScan scan = ScanRecoveries(dir_, kNow);
    std::unique_ptr<tasks::Task> out;
    for (Recovery& r : scan.found)
      if (r.task_id == id) out = std::move(r.session);
    if (scan_out) *scan_out = std::move(scan);
    return out;
  }
  fs::path root_;
  std::string dir_;
  std::string old_;
};

const GridworldTask& AsGrid(const std::unique_ptr<tasks::Task>& t) { return dynamic_cast<const GridworldTask&>(*t); }
const pk::ParkingTask& AsParking(const tasks::Task* t) { return dynamic_cast<const pk::ParkingTask&>(*t); }
const tr::TerrainTask& AsTerrain(const tasks::Task* t) { return dynamic_cast<const tr::TerrainTask&>(*t); }

void WriteText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

TEST_F(Autosave, SavesWhileDirtyAndRecoversAfterACrash) {
  EXPECT_EQ(dir_, (root_ / "apprentice" / "recovery").string());
  std::string world_name;
  {
    Workspace ws;
    Autosaver saver(dir_, 5.0);
    ASSERT_TRUE(saver.Tick(ws, 0.0).ok());
    EXPECT_FALSE(Found("gridworld")) << "a clean document is not autosaved";
    ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
    Grid(ws).Edit("paint", [](gw::Document& d) { gw::PaintCell(&d.world, {1, 1}, 2); });
    ASSERT_TRUE(saver.Tick(ws, 10.0).ok());
    ASSERT_TRUE(Found("gridworld"));
    // a later change is written only once the interval has passed
    ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
    ASSERT_TRUE(saver.Tick(ws, 12.0).ok());
    EXPECT_EQ(AsGrid(Found("gridworld")).doc().demos.trajectories.size(), 1u);
    ASSERT_TRUE(saver.Tick(ws, 16.0).ok());
    EXPECT_EQ(AsGrid(Found("gridworld")).doc().demos.trajectories.size(), 2u);
    world_name = Grid(ws).world().name;
    // the "crash": the workspace goes away without Clean()
  }
  RecoveryScan scan = ScanRecoveries(dir_, kNow);
  ASSERT_EQ(scan.found.size(), 1u);
  EXPECT_TRUE(scan.moved_aside.empty());
  Recovery& r = scan.found.front();
  EXPECT_EQ(r.task_id, "gridworld");
  EXPECT_FALSE(r.older);
  EXPECT_EQ(AsGrid(r.session).world().name, world_name);
  EXPECT_EQ(AsGrid(r.session).world().TerrainAt({1, 1}), 2);
  EXPECT_EQ(AsGrid(r.session).doc().demos.trajectories.size(), 2u);
  EXPECT_TRUE(r.session->Dirty()) << "recovered work is unsaved";
  EXPECT_GT(r.saved_at, 1600000000);
  EXPECT_EQ(r.When().size(), 16u);  // "YYYY-MM-DD HH:MM"
  Workspace next;
  next.SetTask(std::move(r.session));
  EXPECT_TRUE(next.Dirty());
  // saving (no longer dirty) removes the autosave; so does a clean exit
  Autosaver saver(dir_, 5.0);
  ASSERT_TRUE(saver.Tick(next, 100.0).ok());
  ASSERT_TRUE(Found("gridworld"));
  ASSERT_TRUE(next.SaveScenario((root_ / "saved.json").string()).ok());
  ASSERT_TRUE(saver.Tick(next, 200.0).ok());
  EXPECT_FALSE(Found("gridworld"));
  EXPECT_FALSE(fs::exists(dir_ + "/gridworld"));
}

// Every visited task keeps its autosave while another one is shown, through the Task hooks.
TEST_F(Autosave, EveryVisitedTaskIsAutosavedWhileAnotherIsShown) {
  Workspace ws;
  Autosaver saver(dir_, 5.0);
  ASSERT_TRUE(ws.active().ApplyEdit("paint-cell", 3).ok());
  ASSERT_TRUE(ws.SwitchTask("parking-lot").ok());
  const size_t cars = AsParking(&ws.active()).lot().obstacles.size();
  ASSERT_TRUE(ws.active().ApplyEdit("add-parked-car", 1).ok());
  ASSERT_TRUE(ws.active().ApplyEdit("choose-style", 0).ok());
  const size_t demos = AsParking(&ws.active()).demos().size();
  ASSERT_GT(demos, 0u);
  ASSERT_TRUE(ws.SwitchTask("terrain").ok());
  const tr::HeightMap before = AsTerrain(&ws.active()).map();
  ASSERT_TRUE(ws.active().ApplyEdit("primitive", 5).ok());
  const tr::HeightMap edited = AsTerrain(&ws.active()).map();
  ASSERT_NE(edited.heights, before.heights);
  ASSERT_TRUE(ws.SwitchTask("gridworld").ok());  // the parking lot and the terrain are not shown
  ASSERT_TRUE(saver.Tick(ws, 0.0).ok());
  for (const char* id : {"gridworld", "parking-lot", "terrain"})
    EXPECT_TRUE(fs::exists(dir_ + "/" + id + "/latest/info.json")) << id;

  std::unique_ptr<tasks::Task> parking = Found("parking-lot");
  ASSERT_TRUE(parking);
  EXPECT_EQ(AsParking(parking.get()).lot().obstacles.size(), cars + 1);
  EXPECT_EQ(AsParking(parking.get()).demos().size(), demos);
  EXPECT_TRUE(parking->Dirty());
  std::unique_ptr<tasks::Task> terrain = Found("terrain");
  ASSERT_TRUE(terrain);
  const tr::HeightMap& got = AsTerrain(terrain.get()).map();
  ASSERT_EQ(got.heights.size(), edited.heights.size());
  double worst = 0.0;
  for (size_t k = 0; k < got.heights.size(); ++k) worst = std::max(worst, double(std::abs(got.heights[k] - edited.heights[k])));
  EXPECT_LT(worst, 1e-5) << "the recovered map is the edited one";
  EXPECT_EQ(AsTerrain(terrain.get()).demonstration().labels.size(), AsTerrain(ws.FindTask("terrain")).demonstration().labels.size());
  EXPECT_TRUE(terrain->Dirty());

  // a recovered task not shown is kept beside the shown one
  ws.KeepTask(std::move(parking));
  EXPECT_EQ(ws.TaskId(), "gridworld");
  EXPECT_EQ(AsParking(ws.FindTask("parking-lot")).lot().obstacles.size(), cars + 1);
  // saving one task removes its autosave only
  ASSERT_TRUE(ws.SwitchTask("terrain").ok());
  ASSERT_TRUE(ws.SaveScenario((root_ / "board.json").string()).ok());
  ASSERT_TRUE(ws.SaveDemonstrations((root_ / "board.demo.json").string()).ok());
  ASSERT_FALSE(ws.Dirty());
  ASSERT_TRUE(saver.Tick(ws, 100.0).ok());
  EXPECT_FALSE(fs::exists(dir_ + "/terrain"));
  EXPECT_TRUE(fs::exists(dir_ + "/gridworld/latest/info.json"));
}

void DriveFor(pk::ParkingTask& s, double seconds) {
  engine::KeyInput up;
  up.up = true;
  for (int i = 0; i < static_cast<int>(seconds * 60); ++i) s.Keys(up, 1.0 / 60), s.Tick(1.0 / 60);
}

TEST_F(Autosave, TheParkingDriveInProgressIsKept) {
  Workspace ws;
  ASSERT_TRUE(ws.SwitchTask("parking-lot").ok());
  auto& parking = dynamic_cast<pk::ParkingTask&>(ws.active());
  Autosaver saver(dir_, 5.0);
  ASSERT_TRUE(parking.BeginDrive().ok());
  DriveFor(parking, 1.0);
  EXPECT_FALSE(parking.Dirty()) << "the drive is not in the document yet";
  EXPECT_TRUE(parking.HasUnsavedWork());
  ASSERT_TRUE(saver.Tick(ws, 0.0).ok());
  std::unique_ptr<tasks::Task> got = Found("parking-lot");
  ASSERT_TRUE(got);
  ASSERT_EQ(AsParking(got.get()).demos().size(), 1u);
  const pk::Demonstration& d = AsParking(got.get()).demos().front();
  EXPECT_EQ(d.samples.size(), 11u);  // 1 s at 10 Hz
  EXPECT_EQ(d.style, "driven (unfinished, recovered)");
  EXPECT_NEAR(d.samples.back().pose.x, parking.drive()->demo.samples.back().pose.x, 1e-9);
  EXPECT_TRUE(got->Dirty());
  EXPECT_NE(got->Summary().find("unfinished drive"), std::string::npos) << got->Summary();
  // the drive goes on: the next autosave, an interval later, has more of it
  DriveFor(parking, 1.0);
  ASSERT_TRUE(saver.Tick(ws, 2.0).ok());
  EXPECT_EQ(AsParking(Found("parking-lot").get()).demos().front().samples.size(), 11u) << "not before the interval";
  ASSERT_TRUE(saver.Tick(ws, 5.0).ok());
  EXPECT_EQ(AsParking(Found("parking-lot").get()).demos().front().samples.size(), 21u);
  // cancelled: nothing unsaved is left, and the autosave goes
  parking.CancelDrive();
  ASSERT_TRUE(saver.Tick(ws, 20.0).ok());
  EXPECT_FALSE(Found("parking-lot"));
}

TEST_F(Autosave, TheTerrainLabelsBeingPlacedAreKept) {
  Workspace ws;
  ASSERT_TRUE(ws.SwitchTask("terrain").ok());
  auto& terrain = dynamic_cast<tr::TerrainTask&>(ws.active());
  Autosaver saver(dir_, 5.0);
  ASSERT_TRUE(terrain.BeginLabelling().ok());
  std::vector<tr::CellIndex> chosen;
  for (int k = 0; k < 3; ++k) {
    const tr::NominalStep step = terrain.label_session()->Current();
    chosen.push_back({step.nominal.i + 1, step.nominal.j});
    ASSERT_TRUE(terrain.LabelCell(chosen.back()).ok());
  }
  EXPECT_FALSE(terrain.Dirty()) << "the labels are not in the document until Finish";
  EXPECT_TRUE(terrain.HasUnsavedWork());
  ASSERT_TRUE(saver.Tick(ws, 0.0).ok());
  std::unique_ptr<tasks::Task> got = Found("terrain");
  ASSERT_TRUE(got);
  const tr::Demonstration& d = AsTerrain(got.get()).demonstration();
  ASSERT_EQ(d.labels.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(d.labels[k].chosen.i, chosen[k].i);
    EXPECT_EQ(d.labels[k].chosen.j, chosen[k].j);
  }
  EXPECT_EQ(d.body_path.size(), terrain.demonstration().body_path.size());
  // a fourth label, after the interval
  ASSERT_TRUE(terrain.LabelCell(terrain.label_session()->Current().nominal).ok());
  ASSERT_TRUE(saver.Tick(ws, 6.0).ok());
  EXPECT_EQ(AsTerrain(Found("terrain").get()).demonstration().labels.size(), 4u);
}

TEST_F(Autosave, TheGenerationBeforeSurvivesACrashDuringAWrite) {
  Workspace ws;
  Autosaver saver(dir_, 5.0);
  ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
  ASSERT_TRUE(saver.Tick(ws, 0.0).ok());
  ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
  ASSERT_TRUE(saver.Tick(ws, 10.0).ok());
  ASSERT_TRUE(fs::exists(dir_ + "/gridworld/prev/info.json"));
  ASSERT_TRUE(fs::exists(dir_ + "/gridworld/latest/info.json"));
  EXPECT_EQ(AsGrid(Found("gridworld")).doc().demos.trajectories.size(), 2u);

  // a crash in the middle of the next write: latest holds half a scenario and no marker
  fs::remove_all(dir_ + "/gridworld/prev");
  fs::rename(dir_ + "/gridworld/latest", dir_ + "/gridworld/prev");
  WriteText(dir_ + "/gridworld/latest/scenario.json", "{\"format\": \"apprentice.gridworld-scen");
  RecoveryScan scan;
  std::unique_ptr<tasks::Task> got = Found("gridworld", &scan);
  ASSERT_TRUE(got) << "the copy before is offered";
  EXPECT_EQ(AsGrid(got).doc().demos.trajectories.size(), 2u);
  EXPECT_TRUE(scan.found.front().older);
  EXPECT_TRUE(scan.moved_aside.empty()) << "an interrupted write is not damage";
  // the next autosave drops the interrupted one and keeps prev
  ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
  ASSERT_TRUE(saver.Tick(ws, 20.0).ok());
  EXPECT_EQ(AsGrid(Found("gridworld")).doc().demos.trajectories.size(), 3u);
  EXPECT_TRUE(fs::exists(dir_ + "/gridworld/prev/info.json"));

  // the newest copy damaged: moved aside, and the one before is offered
  WriteText(dir_ + "/gridworld/latest/scenario.json", "{\"format\": \"apprentice.gridworld-scen");
  got = Found("gridworld", &scan);
  ASSERT_TRUE(got);
  EXPECT_EQ(AsGrid(got).doc().demos.trajectories.size(), 2u);
  EXPECT_TRUE(scan.found.front().older);
  ASSERT_EQ(scan.moved_aside.size(), 1u);
  EXPECT_NE(scan.moved_aside[0].find("scenario.json"), std::string::npos) << scan.moved_aside[0];
  int moved = 0;
  for (const auto& e : fs::directory_iterator(dir_ + "/damaged"))
    moved += e.path().filename().string().starts_with("gridworld-latest-") && fs::exists(e.path() / "scenario.json");
  EXPECT_EQ(moved, 1) << "moved to damaged/gridworld-latest-TIME, whole";
  EXPECT_FALSE(fs::exists(dir_ + "/gridworld/latest"));
}

// A damaged autosave (malformed JSON, a truncated file, invalid values, a number that overflows a
// double, an unknown task) is moved aside and reported once; the next start finds nothing.
TEST_F(Autosave, DamagedAutosavesAreMovedAsideAndReportedOnce) {
  {
    Workspace ws;
    ASSERT_TRUE(ws.active().ApplyEdit("paint-cell", 1).ok());
    ASSERT_TRUE(ws.SwitchTask("parking-lot").ok());
    ASSERT_TRUE(ws.active().ApplyEdit("add-parked-car", 1).ok());
    ASSERT_TRUE(ws.SwitchTask("terrain").ok());
    ASSERT_TRUE(ws.active().ApplyEdit("brush", 1).ok());
    Autosaver saver(dir_, 5.0);
    ASSERT_TRUE(saver.Tick(ws, 0.0).ok());
  }
  const std::string g = dir_ + "/gridworld/latest/", p = dir_ + "/parking-lot/latest/", t = dir_ + "/terrain/latest/";
  WriteText(g + "info.json", "{ not json");                                                  // malformed
  std::string lot;
  {
    std::ifstream in(p + "scenario.json");
    lot.assign(std::istreambuf_iterator<char>(in), {});
  }
  WriteText(p + "scenario.json", lot.substr(0, lot.size() / 2));                              // truncated
  WriteText(t + "info.json", "{\"format\": \"apprentice.recovery\", \"version\": 1, \"saved_at\": 1e999, \"path\": \"\", "
                             "\"task\": \"terrain\"}");                                       // overflows
  WriteText(dir_ + "/gridworld/prev/info.json", "{\"format\": \"apprentice.recovery\", \"version\": 1, \"saved_at\": -5, "
                                                "\"path\": \"\", \"task\": \"gridworld\"}");  // invalid value
  RecoveryScan scan = ScanRecoveries(dir_, kNow);
  EXPECT_TRUE(scan.found.empty());
  ASSERT_EQ(scan.moved_aside.size(), 4u);
  std::string all;
  for (const std::string& m : scan.moved_aside) all += m + "\n";
  EXPECT_NE(all.find("gridworld/latest/info.json"), std::string::npos) << all;
  EXPECT_NE(all.find("parking-lot/latest/scenario.json"), std::string::npos) << all;
  EXPECT_NE(all.find("terrain/latest"), std::string::npos) << all;
  EXPECT_NE(all.find("gridworld/prev/info.json"), std::string::npos) << all;
  EXPECT_NE(all.find("moved to " + dir_ + "/damaged/"), std::string::npos) << all;
  int moved = 0;
  for (const auto& e : fs::directory_iterator(dir_ + "/damaged")) moved += e.is_directory();
  EXPECT_EQ(moved, 4);
  // the next start: nothing to offer, nothing to report; a clean exit keeps what was moved aside
  RecoveryScan again = ScanRecoveries(dir_, kNow);
  EXPECT_TRUE(again.found.empty());
  EXPECT_TRUE(again.moved_aside.empty());
  RemoveAllRecoveries(dir_);
  EXPECT_TRUE(fs::exists(dir_ + "/damaged"));
}

// A copy whose opening never finished (the start before died in it) is moved aside unopened.
TEST_F(Autosave, ACopyWhoseOpeningNeverFinishedIsNotOpenedAgain) {
  {
    Workspace ws;
    ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
    Autosaver saver(dir_, 5.0);
    ASSERT_TRUE(saver.Tick(ws, 0.0).ok());
  }
  WriteText(dir_ + "/gridworld/latest/opening", "opening\n");
  RecoveryScan scan = ScanRecoveries(dir_, kNow);
  EXPECT_TRUE(scan.found.empty());
  ASSERT_EQ(scan.moved_aside.size(), 1u);
  EXPECT_NE(scan.moved_aside[0].find("stopped while opening"), std::string::npos) << scan.moved_aside[0];
  // an opening that finishes leaves no marker behind
  {
    Workspace ws;
    ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
    Autosaver saver(dir_, 5.0);
    ASSERT_TRUE(saver.Tick(ws, 0.0).ok());
  }
  ASSERT_TRUE(Found("gridworld"));
  EXPECT_FALSE(fs::exists(dir_ + "/gridworld/latest/opening"));
  ASSERT_TRUE(Found("gridworld")) << "offered again on the start after";
}

// An autosave of the layout before generations (DIR/info.json) is still offered.
TEST_F(Autosave, TheLayoutBeforeGenerationsIsStillRecovered) {
  {
    Workspace ws;
    ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
    Autosaver saver(dir_, 5.0);
    ASSERT_TRUE(saver.Tick(ws, 0.0).ok());
  }
  for (const char* f : {"scenario.json", "scenario.demos.json", "info.json"})
    fs::rename(dir_ + "/gridworld/latest/" + f, dir_ + "/" + f);
  fs::remove_all(dir_ + "/gridworld");
  std::unique_ptr<tasks::Task> got = Found("gridworld");
  ASSERT_TRUE(got);
  EXPECT_EQ(AsGrid(got).doc().demos.trajectories.size(), 1u);
  EXPECT_FALSE(fs::exists(dir_ + "/info.json"));
}

}  // namespace
}  // namespace apprentice::gui
