// Crash recovery with the real executable (headless EGL): SIGKILL after edits in every task loses
// at most the last autosave interval, and the next start recovers each task's work; a damaged
// autosave folder never stops a start, the first nor the next (gui/autosave.h).

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <thread>

#include "gui/autosave.h"
#include "run_script.h"
#include "tasks/gridworld/session.h"
#include "tasks/parking_lot/session.h"
#include "tasks/registry.h"
#include "tasks/terrain/session.h"

namespace apprentice::gui {
namespace {

namespace fs = std::filesystem;
using testing::RunResult;
using testing::RunScript;

void WriteText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

std::unique_ptr<tasks::Task> Fresh(const std::string& id) { return tasks::FindTask(id)->make(); }

TEST(Recovery, KillNineLosesAtMostTheLastAutosaveInterval) {
  const fs::path out = fs::path(APPRENTICE_TEST_OUT) / "kill-1";
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string script = std::string(APPRENTICE_TEST_SCRIPTS) + "/kill-1.txt";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    if (chdir(out.c_str()) != 0) _exit(126);
    if (!freopen((out / "stderr.txt").c_str(), "w", stderr)) _exit(126);
    execl(APPRENTICE_EXE, APPRENTICE_EXE, "--headless", "--script", script.c_str(), "--out", out.c_str(), "--size",
          "1024x768", static_cast<char*>(nullptr));
    _exit(127);
  }
  // the edits are done once the screenshot is written; then a few autosave intervals pass
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  int status = 0;
  bool exited = false;
  while (!fs::exists(out / "edits-done.png") && std::chrono::steady_clock::now() < deadline) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!exited) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    kill(pid, SIGKILL);
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
  }
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
      << "the workbench was to be killed while running; stderr: " << testing::Slurp((out / "stderr.txt").string());

  // what the next start finds: each task's work as it was before the kill
  const std::string dir = (out / "recovery").string();
  RecoveryScan scan = ScanRecoveries(dir, 1800000000);
  EXPECT_TRUE(scan.moved_aside.empty()) << scan.moved_aside.front();
  std::map<std::string, std::unique_ptr<tasks::Task>> found;
  for (Recovery& r : scan.found) found[r.task_id] = std::move(r.session);
  ASSERT_EQ(found.size(), 3u);

  auto grid = Fresh("gridworld");
  ASSERT_TRUE(grid->ApplyEdit("paint-cell", 3).ok());
  ASSERT_TRUE(grid->ApplyEdit("add-expert-demonstration", 0).ok());
  EXPECT_EQ(found["gridworld"]->DocumentDigest(), grid->DocumentDigest());
  EXPECT_EQ(found["gridworld"]->ExpectValue("demos"), "1");

  auto parking = Fresh("parking-lot");
  const auto& recovered_lot = dynamic_cast<const tasks::parking::ParkingTask&>(*found["parking-lot"]);
  EXPECT_EQ(recovered_lot.lot().obstacles.size(), dynamic_cast<tasks::parking::ParkingTask&>(*parking).lot().obstacles.size() + 1);
  ASSERT_EQ(recovered_lot.demos().size(), 1u) << "the drive in progress";
  EXPECT_NEAR(static_cast<double>(recovered_lot.demos()[0].samples.size()), 11.0, 1.0) << "1 s of driving at 10 Hz";

  auto terrain = Fresh("terrain");
  ASSERT_TRUE(terrain->ApplyEdit("primitive", 5).ok());
  const auto& recovered_map = dynamic_cast<const tasks::terrain::TerrainTask&>(*found["terrain"]);
  const auto& edited = dynamic_cast<const tasks::terrain::TerrainTask&>(*terrain).map();
  ASSERT_EQ(recovered_map.map().heights.size(), edited.heights.size());
  double worst = 0.0;
  for (size_t k = 0; k < edited.heights.size(); ++k)
    worst = std::max(worst, double(std::abs(recovered_map.map().heights[k] - edited.heights[k])));
  EXPECT_LT(worst, 1e-5);
  EXPECT_EQ(recovered_map.demonstration().labels.size(), 2u) << "the labels being placed";

  // the real start after: Enter recovers each task's work (kill-2.txt checks it in every task)
  const RunResult next = RunScript("kill-2.txt", "kill-2");
  ASSERT_EQ(next.rc, 0) << next.stderr_text;
  EXPECT_NE(next.report["message"].get<std::string>().find("recovered unsaved work"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir)) << "autosave clean removes it";
}

// Damaged autosaves (a truncated file, malformed JSON, a number that overflows a double — which
// made every start abort —, one whose opening never finished) in a folder the workbench starts against twice: it comes up both times, the first
// reports and moves them aside, the second finds nothing.
TEST(Recovery, ADamagedAutosaveFolderNeverStopsTheStart) {
  const fs::path dir = fs::path(APPRENTICE_TEST_OUT) / "damaged-autosave";
  fs::remove_all(dir);
  auto info = [](const std::string& task, const std::string& saved_at) {
    return "{\"format\": \"apprentice.recovery\", \"version\": 1, \"saved_at\": " + saved_at +
           ", \"path\": \"\", \"task\": \"" + task + "\"}";
  };
  WriteText(dir / "gridworld/latest/info.json", "{ \"format\": \"apprentice.rec");                 // truncated
  WriteText(dir / "gridworld/prev/info.json", info("gridworld", "1e999"));  // overflows a double: aborted every start
  WriteText(dir / "parking-lot/latest/info.json", info("parking-lot", "1800000000"));
  WriteText(dir / "parking-lot/latest/scenario.json", "{\"format\": \"apprentice.parking_lot\", [");  // malformed
  WriteText(dir / "terrain/latest/info.json", info("terrain", "1800000000"));
  {
    std::ifstream in(tasks::AssetPath("terrain/training.json"));
    std::string board((std::istreambuf_iterator<char>(in)), {});
    WriteText(dir / "terrain/latest/scenario.json", board);
    WriteText(dir / "terrain/latest/opening", "opening\n");  // the start before died opening it
  }
  const RunResult first = RunScript("damaged-start.txt", "damaged-1");
  ASSERT_EQ(first.rc, 0) << first.stderr_text;
  const std::string said = first.report["last_error"].get<std::string>();
  for (const char* where : {"gridworld/latest", "gridworld/prev", "parking-lot/latest/scenario.json", "terrain/latest"})
    EXPECT_NE(said.find(where), std::string::npos) << where << " not reported in: " << said;
  EXPECT_NE(said.find("moved to"), std::string::npos) << said;
  EXPECT_FALSE(fs::exists(dir / "gridworld/latest"));
  EXPECT_FALSE(fs::exists(dir / "terrain/latest"));
  int moved = 0;
  for (const auto& e : fs::directory_iterator(dir / "damaged")) moved += e.is_directory();
  EXPECT_EQ(moved, 4);

  const RunResult second = RunScript("damaged-start.txt", "damaged-2");
  ASSERT_EQ(second.rc, 0) << second.stderr_text;
  EXPECT_EQ(second.report["last_error"], "") << "nothing is left to report";
}

}  // namespace
}  // namespace apprentice::gui
