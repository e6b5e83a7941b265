// The parking-lot task through the real executable (headless EGL): editing, driving with scripted
// keys and a short deterministic learning run, each screenshot against tests/golden/parking-*.png,
// and the report's parking section. Tolerance and golden updates: golden.h.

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

TEST(ParkingGoldens, EditDriveLearnMatchTheirGoldens) {
  const RunResult r = RunScript("goldens-parking.txt", "goldens-parking");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  ASSERT_TRUE(r.report.is_object());
  ASSERT_EQ(r.report["screenshots"].size(), 5u);
  for (const json& shot : r.report["screenshots"])
    apprentice::gui::testing::ExpectMatchesGolden(shot["file"], APPRENTICE_GOLDEN_DIR, shot["name"]);
  const json& p = r.report["parking-lot"];
  ASSERT_TRUE(p.is_object()) << r.report.dump(2);
  EXPECT_EQ(p["lot"], "test-behind");
  EXPECT_TRUE(p["valid"].get<bool>());
  // the run learned from the reverse demonstrations and planned test-behind with its cost
  ASSERT_TRUE(p["learning"].is_object());
  EXPECT_GE(p["learning"]["behaviours"].get<int>(), 3);
  ASSERT_TRUE(p["learned_plan"].is_object());
  EXPECT_TRUE(p["learned_plan"]["current"].get<bool>());
  EXPECT_EQ(p["learned_plan"]["plans"].get<int>(), 1);
}

}  // namespace

namespace {

TEST(ParkingGoldens, BadInputFailsWithAClearMessage) {
  const RunResult learn = RunScript("parking-error-learn.txt", "parking-error-learn");
  EXPECT_NE(learn.rc, 0);
  EXPECT_NE(learn.stderr_text.find("parking-error-learn.txt:3: no demonstrations to learn from: drive one (Demos tab) or load a style"),
            std::string::npos)
      << learn.stderr_text;
  const RunResult style = RunScript("parking-error-style.txt", "parking-error-style");
  EXPECT_NE(style.rc, 0);
  EXPECT_NE(style.stderr_text.find("ship for the training lots only"), std::string::npos) << style.stderr_text;
  // the document is kept: the report still describes the test lot
  EXPECT_EQ(style.report["parking-lot"]["lot"], "test-aisle");
}

}  // namespace

namespace {

// The texture cache counts each drawing of a cached layer into its texture; the script's
// `expect json renderer.layer_renders` lines say when the lot must have been drawn again (a
// document change, a zoom) and when not (frames, the pointer moving).
TEST(TextureCache, TheLotIsRedrawnOnlyWhenItChanges) {
  const RunResult r = RunScript("texture-cache-parking.txt", "texture-cache-parking", "", "--headless", "800x600");
  ASSERT_EQ(r.rc, 0) << r.stderr_text << r.report.dump(2).substr(0, 2000);
  EXPECT_EQ(r.report["renderer"]["layer_renders"], 4);
}

}  // namespace
