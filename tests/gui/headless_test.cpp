// End-to-end workbench tests through the real executable: headless EGL sessions (screenshots
// against tests/golden within a tolerance, semantic checks of the JSON report, script errors with
// line numbers) and the GLFW window under xvfb-run. Nothing is skipped: no EGL, no Xvfb = failure.
//
// Tolerance and golden updates (APPRENTICE_UPDATE_GOLDENS=1): golden.h.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "golden.h"
#include "run_script.h"
#include "gui/image_io.h"
#include "tasks/gridworld/gridworld.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using apprentice::gui::testing::kChannelThreshold;  // tolerances: golden.h

const std::string kExe = APPRENTICE_EXE;
const std::string kGoldens = APPRENTICE_GOLDEN_DIR;

using apprentice::gui::testing::RunResult;
using apprentice::gui::testing::RunScript;
using apprentice::gui::testing::Slurp;

std::set<std::pair<int, int>> Cells(const json& cells) {
  std::set<std::pair<int, int>> out;
  for (const json& c : cells) out.insert({c[0].get<int>(), c[1].get<int>()});
  return out;
}

int RockCells(const json& cells) {
  const auto world = apprentice::tasks::gridworld::ToyNavigationWorld();
  int n = 0;
  for (const json& c : cells) n += world.TerrainAt({c[0].get<int>(), c[1].get<int>()}) == 2;
  return n;
}

void ExpectMatchesGolden(const std::string& actual_path, const std::string& name) {
  apprentice::gui::testing::ExpectMatchesGolden(actual_path, kGoldens, name);
}

TEST(Headless, SmokeRunWritesScreenshotAndReport) {
  const RunResult r = RunScript("smoke.txt", "smoke");
  ASSERT_EQ(r.rc, 0) << r.stderr_text << "\n(no EGL context is a failure, not a skip)";
  ASSERT_TRUE(r.report.is_object());
  EXPECT_EQ(r.report["format"], "apprentice.workbench-report");
  EXPECT_TRUE(r.report["ok"].get<bool>());
  EXPECT_EQ(r.report["size"], json::array({1280, 800}));
  ASSERT_EQ(r.report["screenshots"].size(), 1u);
  EXPECT_TRUE(fs::exists(r.out + "/smoke.png"));
  EXPECT_TRUE(r.report["plan"]["converged"].get<bool>());
  EXPECT_LT(r.report["timing"]["startup_ms"].get<double>(), 5000.0);
}

TEST(Headless, EglDeviceSelection) {
  const RunResult r = RunScript("smoke.txt", "device0", "", "--headless --egl-device 0");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  EXPECT_EQ(r.report["platform"].get<std::string>().rfind("egl-device 0", 0), 0u) << r.report["platform"];
  const RunResult bad = RunScript("smoke.txt", "device99", "", "--headless --egl-device 99");
  EXPECT_EQ(bad.rc, 3);
  EXPECT_NE(bad.stderr_text.find("--egl-device 99"), std::string::npos) << bad.stderr_text;
}

TEST(Headless, ScriptErrorsExitNonZeroWithTheLineNumber) {
  const RunResult r = RunScript("error.txt", "error");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.stderr_text.find("error.txt:3: unknown command \"no-such-command\""), std::string::npos) << r.stderr_text;
  ASSERT_TRUE(r.report.is_object());  // the report is written even then
  EXPECT_FALSE(r.report["ok"].get<bool>());
  EXPECT_EQ(r.report["error"]["line"], 3);
  EXPECT_TRUE(r.report["screenshots"].empty());
}

// `commands` lists the general command table in the report; a bad argument fails before the
// command runs, naming the command and the argument's range
TEST(Headless, CommandsListTheTableAndBadArgumentsNameTheirRange) {
  const RunResult r = RunScript("commands.txt", "commands");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.stderr_text.find("commands.txt:4: drag: steps must be an integer in [1, 100000], got \"2000000000\""),
            std::string::npos)
      << r.stderr_text;
  ASSERT_TRUE(r.report.is_object());
  EXPECT_EQ(r.report["error"]["line"], 4);
  EXPECT_EQ(r.report["frames"], 2) << "the bad drag ran no frames";
  const json& commands = r.report["commands"];
  ASSERT_TRUE(commands.is_array());
  std::set<std::string> names;
  for (const json& c : commands) {
    names.insert(c["name"].get<std::string>());
    EXPECT_EQ(c["usage"].get<std::string>().rfind(c["name"].get<std::string>(), 0), 0u) << c;
    EXPECT_FALSE(c["help"].get<std::string>().empty()) << c;
  }
  for (const char* name : {"commands", "open preset", "drag", "screenshot", "learn", "learn run", "wait converged", "expect"})
    EXPECT_TRUE(names.count(name)) << name;
}

TEST(Headless, BadUsageAndMissingFiles) {
  EXPECT_EQ(WEXITSTATUS(std::system(("'" + kExe + "' --headless 2>/dev/null").c_str())), 2);
  EXPECT_EQ(WEXITSTATUS(std::system(("'" + kExe + "' --headless --script /nonexistent --out /tmp/x 2>/dev/null").c_str())), 1);
  // no display: one line pointing at --headless, non-zero
  const std::string out = (fs::path(APPRENTICE_TEST_OUT) / "nodisplay.txt").string();
  const int status = std::system(("env -u DISPLAY -u WAYLAND_DISPLAY '" + kExe + "' 2>'" + out + "'").c_str());
  EXPECT_NE(WEXITSTATUS(status), 0);
  const std::string text = Slurp(out);
  EXPECT_NE(text.find("--headless"), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
}

// every compared learner's learned path (the scene's rollouts) starts on the world's start cell,
// ends on its goal and moves one cell at a time
void ExpectPathsFromStartToGoal(const json& report) {
  const json& compare = report["learner"]["compare"];
  ASSERT_FALSE(compare.empty());
  const json& start = report["world"]["starts"][0];
  const json& goal = report["world"]["goal"];
  ASSERT_TRUE(goal.is_array());
  for (const json& c : compare) {
    SCOPED_TRACE(c["id"].get<std::string>());
    ASSERT_TRUE(c.contains("path")) << c;
    const json& cells = c["path"]["cells"];
    ASSERT_GE(cells.size(), 2u) << c["path"];
    EXPECT_EQ(cells.front(), start);
    EXPECT_EQ(cells.back(), goal);
    EXPECT_TRUE(c["path"]["reaches_goal"].get<bool>());
    EXPECT_FALSE(c["path"]["policy"].get<std::string>().empty());
    for (size_t i = 1; i < cells.size(); ++i) {
      const int d = std::abs(cells[i][0].get<int>() - cells[i - 1][0].get<int>()) +
                    std::abs(cells[i][1].get<int>() - cells[i - 1][1].get<int>());
      EXPECT_LE(d, 1) << "step " << i;
    }
  }
}

TEST(Goldens, LearnPlotsAndCompareMatchTheirGoldens) {
  const RunResult r = RunScript("goldens-compare.txt", "goldens-compare");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  ASSERT_EQ(r.report["screenshots"].size(), 5u);
  for (const json& shot : r.report["screenshots"]) ExpectMatchesGolden(shot["file"], shot["name"]);
  // the comparison ran last, on the toy world: every learner's path from the start to the goal
  ExpectPathsFromStartToGoal(r.report);
  const json& compare = r.report["learner"]["compare"];
  ASSERT_EQ(compare.size(), 3u);
  EXPECT_EQ(compare[0]["id"], "projection");
  EXPECT_EQ(compare[1]["id"], "max-margin");
  EXPECT_EQ(compare[2]["id"], "maxent");
}

TEST(Goldens, EveryViewMatchesItsGolden) {
  const RunResult r = RunScript("goldens.txt", "goldens");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  ASSERT_GE(r.report["screenshots"].size(), 7u);
  for (const json& shot : r.report["screenshots"]) ExpectMatchesGolden(shot["file"], shot["name"]);
}

TEST(Goldens, LearnTabMatchesItsGoldens) {
  const RunResult r = RunScript("goldens-learn.txt", "goldens-learn");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  ASSERT_EQ(r.report["screenshots"].size(), 3u);
  for (const json& shot : r.report["screenshots"]) ExpectMatchesGolden(shot["file"], shot["name"]);
  // the last screen is Teach mode after three maxent steps, with its explanation
  const json& learner = r.report["learner"];
  EXPECT_EQ(learner["learner"], "maxent");
  EXPECT_TRUE(learner["teach"].get<bool>());
  EXPECT_EQ(learner["run"]["iteration_count"], 3);
  EXPECT_NE(learner["explanation"].get<std::string>().find("gradient"), std::string::npos) << learner["explanation"];
}

// index of the smallest entry
size_t ArgMin(const json& values) {
  size_t best = 0;
  for (size_t i = 1; i < values.size(); ++i)
    if (values[i].get<double>() < values[best].get<double>()) best = i;
  return best;
}

TEST(Scripts, ClickToDemonstrateThenLearn) {
  const RunResult r = RunScript("learn.txt", "learn");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  const json& demos = r.report["demonstrations"];
  ASSERT_EQ(demos.size(), 2u);
  for (const json& d : demos) EXPECT_EQ(RockCells(d["cells"]), 0);  // the demonstrations avoid the rocks
  const json& learner = r.report["learner"];
  const json& features = r.report["weights"]["features"];
  ASSERT_EQ(features.size(), 4u);
  ASSERT_EQ(features[2], "terrain:rocks");
  // maxent is the last run; its learned weights put the avoided terrain lowest
  EXPECT_EQ(learner["run"]["id"], "maxent");
  EXPECT_EQ(learner["run"]["state"], "finished");
  EXPECT_EQ(ArgMin(learner["run"]["learned_weights"]), 2u) << learner["run"]["learned_weights"];
  EXPECT_EQ(learner["run"]["iterations"].size(), learner["run"]["iteration_count"].get<size_t>());
  // and so do projection's (from its result file, written by `save result`)
  const json projection = json::parse(Slurp(r.out + "/projection.result.json"), nullptr, false);
  ASSERT_TRUE(projection.is_object());
  EXPECT_EQ(projection["algorithm"], "projection");
  EXPECT_EQ(ArgMin(projection["final"]["weights"]), 2u) << projection["final"]["weights"];
  // compare ran both on the same demonstrations
  const json& compare = learner["compare"];
  ASSERT_EQ(compare.size(), 2u);
  EXPECT_EQ(compare[0]["id"], "projection");
  EXPECT_EQ(compare[1]["id"], "maxent");
  EXPECT_EQ(compare[0]["mu_expert"], compare[1]["mu_expert"]);
  for (const json& c : compare) {
    EXPECT_EQ(c["state"], "finished");
    EXPECT_EQ(ArgMin(c["learned_weights"]), 2u) << c["id"] << ": " << c["learned_weights"];
    EXPECT_TRUE(c["metrics"].is_object());  // numbers, or the error text while metrics are missing
  }
  ExpectPathsFromStartToGoal(r.report);
  // the learned path of the last run (maxent: its one policy's most likely actions) reaches the goal
  const json& path = learner["selected_path"];
  ASSERT_TRUE(path.is_object()) << learner;
  ASSERT_GE(path["cells"].size(), 2u);
  EXPECT_EQ(path["cells"].front(), r.report["world"]["starts"][0]);
  EXPECT_EQ(path["cells"].back(), r.report["world"]["goal"]);
  EXPECT_TRUE(path["reaches_goal"].get<bool>());
  EXPECT_TRUE(r.report["overlays"]["path"].get<bool>());
}

TEST(Scripts, AutosaveThenRecoverAfterACrash) {
  const RunResult crashed = RunScript("autosave-1.txt", "autosave-1");
  ASSERT_EQ(crashed.rc, 0) << crashed.stderr_text;
  const std::string dir = crashed.out + "/recovery";
  ASSERT_TRUE(fs::exists(dir + "/gridworld/latest/info.json")) << "no autosave left behind";
  const RunResult next = RunScript("autosave-2.txt", "autosave-2");
  ASSERT_EQ(next.rc, 0) << next.stderr_text;
  // the recovered world has the rocks painted before the "crash" and the expert's demonstration
  const json& counts = next.report["world"]["terrain_counts"];
  EXPECT_EQ(counts["rocks"], 16 + 3);
  EXPECT_EQ(next.report["demonstrations"].size(), 1u);
  EXPECT_TRUE(next.report["dirty"].get<bool>());
  EXPECT_NE(next.report["message"].get<std::string>().find("recovered unsaved work"), std::string::npos)
      << next.report["message"];
  EXPECT_FALSE(fs::exists(dir)) << "autosave clean removes it";
}

TEST(Scripts, EditUndoRedoSave) {
  const RunResult r = RunScript("edit.txt", "edit");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  const json& counts = r.report["world"]["terrain_counts"];
  // toy world: 15 path, 38 grass, 16 rocks, 1 goal; brush: 4 path -> rocks; rectangle: 6 grass -> path;
  // the flood fill was undone
  EXPECT_EQ(counts["path"], 15 - 4 + 6);
  EXPECT_EQ(counts["grass"], 38 - 6);
  EXPECT_EQ(counts["rocks"], 16 + 4);
  EXPECT_EQ(r.report["undo_depth"], 4);  // brush, rectangle, start, goal
  EXPECT_EQ(r.report["redo_depth"], 0);
  EXPECT_FALSE(r.report["dirty"].get<bool>());
  EXPECT_EQ(Cells(r.report["world"]["starts"]), (std::set<std::pair<int, int>>{{0, 3}, {5, 0}}));
  EXPECT_EQ(r.report["world"]["goal"], json::array({8, 6}));
  // the saved file holds the same world
  auto saved = apprentice::tasks::gridworld::LoadScenario(r.out + "/edited.json");
  ASSERT_TRUE(saved.ok()) << saved.error().message;
  EXPECT_EQ(saved->TerrainAt({0, 0}), 2);
  EXPECT_EQ(saved->TerrainAt({1, 6}), 0);
  EXPECT_EQ(saved->starts.size(), 2u);
}

TEST(Scripts, SwitchingTasksKeepsTheGridworld) {
  const RunResult r = RunScript("tasks.txt", "tasks");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  EXPECT_EQ(r.report["task"], "gridworld");
  // the brush stroke on the toy world (path → rocks at (1, 1)) is still there after the visits
  EXPECT_EQ(r.report["world"]["terrain_counts"]["rocks"], 16 + 1);
  EXPECT_TRUE(r.report["dirty"].get<bool>());
}

TEST(Scripts, DemonstrateAndReplan) {
  const RunResult r = RunScript("demo.txt", "demo");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  const json& demos = r.report["demonstrations"];
  ASSERT_EQ(demos.size(), 3u);
  // clicked: along shortest routes, reaching the goal, never on rocks
  EXPECT_EQ(demos[0]["cells"].front(), json::array({0, 3}));
  EXPECT_EQ(demos[0]["cells"].back(), json::array({9, 6}));
  EXPECT_EQ(demos[0]["length"], 1 + 3 + 9 + 6);
  EXPECT_EQ(RockCells(demos[0]["cells"]), 0);
  // driven with the arrow keys, one cell taken back
  EXPECT_EQ(demos[1]["cells"], json::parse("[[0,3],[0,4],[0,5],[0,6],[1,6]]"));
  EXPECT_EQ(demos[1]["actions"], json::parse("[\"north\",\"north\",\"north\",\"east\"]"));
  // the expert: greedy under the true weights, to the goal, avoiding the rocks
  EXPECT_EQ(demos[2]["cells"].back(), json::array({9, 6}));
  EXPECT_EQ(RockCells(demos[2]["cells"]), 0);
  // the saved demonstrations load back into the toy world
  const auto world = apprentice::tasks::gridworld::ToyNavigationWorld();
  auto loaded = apprentice::tasks::gridworld::LoadDemonstrations(r.out + "/demos.json", world);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->trajectories.size(), 3u);
  // what-if: rocks −1 and path −10 make the greedy route cross the rocks
  const json& plan = r.report["plan"];
  EXPECT_TRUE(plan["current"].get<bool>());
  EXPECT_GT(RockCells(plan["greedy_path"]), 0);
  EXPECT_EQ(plan["greedy_path"].back(), json::array({9, 6}));
  EXPECT_DOUBLE_EQ(r.report["weights"]["what_if"][2].get<double>(), -1.0);
}

TEST(Scripts, FileErrorsAndConfirm) {
  fs::remove_all("/tmp/apprentice-files-test");  // the Save dialog lists it (empty): fixed, it shows in the golden
  fs::create_directories("/tmp/apprentice-files-test");
  const RunResult r = RunScript("files.txt", "files");
  fs::remove_all("/tmp/apprentice-files-test");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  EXPECT_NE(r.report["last_error"].get<std::string>().find("/nonexistent-folder/toy.json"), std::string::npos);
  EXPECT_EQ(r.report["world"]["name"], "abbeel-ng-32-seed1");  // discarded after confirming
  EXPECT_FALSE(r.report["dirty"].get<bool>());
  for (const json& shot : r.report["screenshots"]) ExpectMatchesGolden(shot["file"], shot["name"]);
}

// issue 20: the workbench's own file chooser (the script drives it as a person's keys do)
TEST(Scripts, FileBrowserOpensChecksAndAsks) {
  const fs::path dir = "/tmp/apprentice-file-browser";  // fixed: its path shows in the golden
  fs::remove_all(dir);
  fs::create_directories(dir / "lots");
  fs::create_directories(dir / "runs");
  for (const char* name : {"a.json", "b.demos.json", "notes.txt", ".hidden.json"}) std::ofstream(dir / name) << "{}\n";
  const RunResult r = RunScript("file-browser.txt", "file-browser", "", "--headless", "1024x768");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  // the Save over a.json replaced it with the gridworld scenario
  auto saved = nlohmann::json::parse(Slurp((dir / "a.json").string()), nullptr, false);
  ASSERT_TRUE(saved.is_object());
  EXPECT_FALSE(saved.empty());
  EXPECT_EQ(r.report["world"]["name"], "toy-navigation");  // opened through the browser, kept over the question
  for (const json& shot : r.report["screenshots"]) ExpectMatchesGolden(shot["file"], shot["name"]);
  fs::remove_all(dir);
}

TEST(Scripts, ExportScreenshotFromTheMenu) {
  const RunResult r = RunScript("export.txt", "export");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  auto exported = apprentice::gui::ReadPng(r.out + "/exported-by-menu.png");
  ASSERT_TRUE(exported.ok()) << exported.error().message;
  EXPECT_EQ(exported->width, 1280);
  // the dialog is gone from the exported frame: it matches the plain screenshot taken afterwards
  auto plain = apprentice::gui::ReadPng(r.out + "/after-export.png");
  ASSERT_TRUE(plain.ok());
  EXPECT_LT(apprentice::gui::CompareImages(*exported, *plain, kChannelThreshold).fraction, 0.01);
}

TEST(Window, GlfwUnderXvfbRunsTheSameScript) {
  ASSERT_EQ(std::system("command -v xvfb-run >/dev/null 2>&1"), 0) << "xvfb-run is missing (package xvfb)";
  const RunResult r = RunScript("window.txt", "window", "xvfb-run -a -s '-screen 0 1280x800x24' ", "");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  ASSERT_TRUE(r.report.is_object());
  EXPECT_EQ(r.report["platform"].get<std::string>().rfind("glfw", 0), 0u) << r.report["platform"];
  ASSERT_EQ(r.report["screenshots"].size(), 1u);
  // the window shows the same pixels as the off-screen golden
  ExpectMatchesGolden(r.report["screenshots"][0]["file"], "toy-value-policy");
}

}  // namespace

namespace {

// Present mode and the Learn tab at 1024×768, 1280×800 and 1920×1080, text 1× and 1.5×, and at
// 1920×1080 2×: the layout checks stand in for twelve PNGs, two goldens for the rest; and a missing menu title fails the golden comparison although it is a tiny share of the image
TEST(Layout, FitsEverySizeAndTextSizeInPresentModeAndWithTheSidePanel) {
  const RunResult r = RunScript("layout-matrix.txt", "layout-matrix");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  ASSERT_EQ(r.report["screenshots"].size(), 2u);
  for (const json& shot : r.report["screenshots"]) ExpectMatchesGolden(shot["file"], shot["name"]);
  // the menu bar without its Edit and View titles (as a golden from before a menu existed, whose
  // later titles sit elsewhere): a few hundred pixels, dense in one place
  auto image = apprentice::gui::ReadPng(r.out + "/present-1024x768.png");
  ASSERT_TRUE(image.ok());
  apprentice::gui::Image cut = *image;
  const uint8_t* bg = &cut.rgba[(static_cast<size_t>(6) * cut.width + cut.width - 4) * 4];  // the bar's far right
  const std::array<uint8_t, 4> fill{bg[0], bg[1], bg[2], 255};
  for (int y = 2; y < 22; ++y)
    for (int x = 52; x < 150; ++x) std::copy(fill.begin(), fill.end(), &cut.rgba[(static_cast<size_t>(y) * cut.width + x) * 4]);
  const auto diff = apprentice::gui::CompareImages(cut, *image, kChannelThreshold);
  int px = 0, py = 0;
  EXPECT_LT(diff.fraction, apprentice::gui::testing::kMaxDifferingFraction) << "the share alone would pass it";
  EXPECT_GT(apprentice::gui::testing::DensestPatch(diff.diff, &px, &py), apprentice::gui::testing::kMaxPatchPixels)
      << diff.differing << " pixels differ";
}

}  // namespace
