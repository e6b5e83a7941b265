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
#include "run_script.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using apprentice::gui::testing::RunResult;
using apprentice::gui::testing::RunScript;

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
