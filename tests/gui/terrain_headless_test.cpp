// The terrain task through the real executable (headless EGL): painting, labelling and a learned
// crossing against tests/golden/terrain-*.png, and the report's account of each (gui/script.cpp,
// docs/workbench-terrain.md). Tolerance and updates: golden.h.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "golden.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct RunResult {
  int rc = -1;
  std::string stderr_text;
  json report;
};

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// as headless_test.cpp's RunScript, headless only
RunResult RunScript(const std::string& script, const std::string& name) {
  RunResult r;
  const std::string out = (fs::path(APPRENTICE_TEST_OUT) / name).string();
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string err = out + "/stderr.txt";
  const std::string cmd = "cd '" + out + "' && '" + std::string(APPRENTICE_EXE) + "' --headless --script '" +
                          APPRENTICE_TEST_SCRIPTS + "/" + script + "' --out '" + out + "' --size 1280x800 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.stderr_text = Slurp(err);
  if (fs::exists(out + "/report.json")) r.report = json::parse(Slurp(out + "/report.json"), nullptr, false);
  return r;
}

TEST(TerrainGoldens, PaintLabelAndCrossMatchTheirGoldens) {
  const RunResult r = RunScript("goldens-terrain.txt", "goldens-terrain");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  ASSERT_EQ(r.report["screenshots"].size(), 3u);
  for (const json& shot : r.report["screenshots"])
    apprentice::gui::testing::ExpectMatchesGolden(shot["file"], APPRENTICE_GOLDEN_DIR, shot["name"]);
  const json& t = r.report["terrain"];
  EXPECT_EQ(t["terrain"]["name"], "test-rocks");
  EXPECT_EQ(t["learned"]["learner"], "hal");
  EXPECT_EQ(t["learned"]["iterations"], 40);
  EXPECT_EQ(t["learned"]["terrain"], "training");
  EXPECT_TRUE(t["crossing"]["success"].get<bool>()) << t["crossing"].dump();
  EXPECT_LE(t["crossing"]["bad_footholds"].get<int>(), 2);
  EXPECT_EQ(t["crossing"]["shown_step"].get<double>(), t["crossing"]["steps"].get<double>());
  // the flat weights, crossed first on the same pair, fail where the learned ones cross
  EXPECT_EQ(t["previous_crossing"]["weights"], "flat");
  EXPECT_FALSE(t["previous_crossing"]["success"].get<bool>());
  EXPECT_GT(t["previous_crossing"]["bad_footholds"].get<int>(), 2);
  EXPECT_EQ(t["comparison"][0]["successes"], 5);
  EXPECT_EQ(t["comparison"][1]["successes"], 0);
}

}  // namespace
