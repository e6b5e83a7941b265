// Issue 20's test engineer, through the real executable: the script assertions (`expect json`,
// `expect screenshot`), the report's sections per task and the state at each screenshot, plan
// times only under "timing", the traps (a cell outside the world, another task's command) failing
// with the script's line, and `apprentice image-diff` for CI scripts.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "gui/image_io.h"
#include "run_script.h"

namespace fs = std::filesystem;
using nlohmann::json;
using apprentice::gui::testing::RunResult;
using apprentice::gui::testing::RunScript;
using apprentice::gui::testing::Slurp;

namespace {

const std::string kExe = APPRENTICE_EXE;

// writes a script under the test output folder (not under RunScript's fresh one) and runs it
RunResult RunText(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(APPRENTICE_TEST_OUT) / "generated-scripts";
  fs::create_directories(dir);
  const std::string file = (dir / (name + ".txt")).string();
  std::ofstream(file) << text;
  return RunScript(file, name);
}

// `apprentice ARGS`: its exit status and stdout+stderr
int RunApprentice(const std::string& args, std::string* output) {
  // one file per process and call: ctest -j runs this executable's tests side by side, and a
  // shared name let one test read another's output (seen in CI: image-diff's "same:" line
  // replaced by the --help text)
  static int calls = 0;
  const std::string out = (fs::path(APPRENTICE_TEST_OUT) / ("run-apprentice-" + std::to_string(getpid()) + "-" +
                                                             std::to_string(++calls) + ".txt")).string();
  const int status = std::system(("'" + kExe + "' " + args + " >'" + out + "' 2>&1").c_str());
  *output = Slurp(out);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// true when some value anywhere under `j` is keyed `key`
bool HasKey(const json& j, const std::string& key) {
  if (j.is_object())
    for (const auto& item : j.items())
      if (item.key() == key || HasKey(item.value(), key)) return true;
  if (j.is_array())
    for (const json& e : j)
      if (HasKey(e, key)) return true;
  return false;
}

TEST(Scripts, AssertionsReportSectionsAndTraps) {
  const RunResult r = RunScript("assertions.txt", "assertions");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  const json& rep = r.report;
  EXPECT_EQ(rep["tried_failures"], 3);  // the false expectation and the two traps
  // one section per visited task, kept; the top level is the active task's document
  EXPECT_EQ(rep["task"], "terrain");
  ASSERT_TRUE(rep.contains("gridworld") && rep.contains("terrain")) << rep.dump().substr(0, 400);
  EXPECT_TRUE(rep["gridworld"]["dirty"].get<bool>());
  EXPECT_TRUE(rep["terrain"]["dirty"].get<bool>());
  EXPECT_TRUE(rep["dirty"].get<bool>());
  EXPECT_FALSE(rep.contains("undo_depth")) << "the gridworld's undo depth at the top while the terrain is active";
  EXPECT_FALSE(rep.contains("world")) << "the gridworld's world at the top while the terrain is active";
  // wall-clock times only under "timing"
  EXPECT_FALSE(HasKey(rep, "millis"));
  EXPECT_TRUE(rep["timing"]["plan_ms"].contains("gridworld"));
  // the state at each screenshot, under its name
  std::map<std::string, json> state;
  for (const json& s : rep["screenshots"]) state[s["name"]] = s["state"];
  ASSERT_EQ(state.size(), 4u);
  EXPECT_EQ(state["weights-first"]["task"], "gridworld");
  EXPECT_EQ(state["learned"]["learner"]["iterations"], 3);
  EXPECT_EQ(state["terrain-brushed"]["task"], "terrain");
  EXPECT_TRUE(state["terrain-brushed"]["dirty"].get<bool>());
  // Reset: the scene's weights are the what-if weights from before the run, not the learned ones
  const json before = state["weights-first"]["gridworld"]["weights"]["what_if"];
  const json learned = state["learned"]["gridworld"]["weights"]["what_if"];
  const json after = state["reset"]["gridworld"]["weights"]["what_if"];
  EXPECT_NE(learned, before) << "the scene showed no learned weights to go back from";
  EXPECT_EQ(after, before);
}

TEST(Scripts, TrapsFailNamingTheLine) {
  RunResult r = RunText("trap-cell", "open preset toy-navigation\n# a cell far outside the 10 x 7 world\nclick cell 50 50\n");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.stderr_text.find("trap-cell.txt:3: cell 50 50 is outside the world"), std::string::npos) << r.stderr_text;
  r = RunText("trap-task", "task terrain\nterrain rocks\n");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.stderr_text.find("trap-task.txt:2: "), std::string::npos) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("\"terrain rocks\" is the gridworld task's command (terrain N|NAME)"), std::string::npos)
      << r.stderr_text;
  // the terrain's own commands still reach it; an unknown one of its family gets the terrain's message
  r = RunText("trap-own", "task terrain\nterrain contours off\nterrain tool nonsense\n");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.stderr_text.find("trap-own.txt:3: terrain tool: expected one of"), std::string::npos) << r.stderr_text;
  // expect screenshot against a different image fails, naming both and leaving the diff
  r = RunText("shot-differs", "open preset toy-navigation\npanel learn\nexpect screenshot learn-tab " + std::string(APPRENTICE_GOLDEN_DIR) +
                                  "/toy-terrain-weights.png\n");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.stderr_text.find("learn-tab differs from"), std::string::npos) << r.stderr_text;
  EXPECT_TRUE(fs::exists(r.out + "/learn-tab.diff.png"));
}

TEST(Cli, ImageDiffExitCodes) {
  const std::string golden = std::string(APPRENTICE_GOLDEN_DIR) + "/toy-terrain-weights.png";
  std::string out;
  EXPECT_EQ(RunApprentice("image-diff '" + golden + "' '" + golden + "'", &out), 0) << out;
  EXPECT_EQ(out.rfind("same: ", 0), 0u) << out;
  // a 40 x 20 block blanked: 0.08 % of the image, under the share, but dense in one square
  auto image = apprentice::gui::ReadPng(golden);
  ASSERT_TRUE(image.ok());
  for (int y = 100; y < 120; ++y)
    for (int x = 100; x < 140; ++x)
      for (int c = 0; c < 3; ++c) {
        uint8_t& v = image->rgba[(static_cast<size_t>(y) * image->width + x) * 4 + c];
        v = v < 128 ? 255 : 0;
      }
  const std::string cut = (fs::path(APPRENTICE_TEST_OUT) / "image-diff-cut.png").string();
  ASSERT_TRUE(apprentice::gui::WritePng(cut, *image).ok());
  const std::string diff = (fs::path(APPRENTICE_TEST_OUT) / "image-diff-diff.png").string();
  fs::remove(diff);
  EXPECT_EQ(RunApprentice("image-diff '" + cut + "' '" + golden + "' --diff '" + diff + "'", &out), 1) << out;
  EXPECT_EQ(out.rfind("differ: ", 0), 0u) << out;
  EXPECT_NE(out.find("800 of them in the 48-px square"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(diff));
  // the share alone is not the rule: 100 % tolerance still catches the dense block
  EXPECT_EQ(RunApprentice("image-diff '" + cut + "' '" + golden + "' --tolerance 100", &out), 1) << out;
  EXPECT_EQ(RunApprentice("image-diff '" + cut + "' /nonexistent.png", &out), 2) << out;
  EXPECT_EQ(RunApprentice("image-diff '" + cut + "'", &out), 2) << out;
  EXPECT_EQ(RunApprentice("image-diff a.png b.png --tolerance x", &out), 2) << out;
}

TEST(Cli, HelpSaysHowToOpenTheWorkbenchAndRunHeadless) {
  std::string out;
  EXPECT_EQ(RunApprentice("--help", &out), 0);
  EXPECT_NE(out.find("open the workbench window"), std::string::npos) << out;
  EXPECT_NE(out.find("--headless --script FILE --out DIR"), std::string::npos) << out;
  EXPECT_NE(out.find("image-diff"), std::string::npos) << out;
  EXPECT_NE(out.find("solve"), std::string::npos) << out;  // and the batch commands still
}

}  // namespace
