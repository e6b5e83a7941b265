// Fleet mode through the real executable (headless EGL, tests/gui/scripts/fleet.txt): three
// robot-gated robots on the lecture toy, two waiting for help and one driven by the person, the
// screenshot against tests/golden/fleet-robot-gated.png. Tolerance and golden updates: golden.h.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "golden.h"
#include "run_script.h"

namespace {

TEST(FleetGoldens, RobotGatedFleetWithRequests) {
  const apprentice::gui::testing::RunResult r =
      apprentice::gui::testing::RunScript("fleet.txt", "fleet", "", "--headless", "1024x768");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  ASSERT_EQ(r.report["screenshots"].size(), 1u);
  const nlohmann::json& shot = r.report["screenshots"][0];
  apprentice::gui::testing::ExpectMatchesGolden(shot["file"], APPRENTICE_GOLDEN_DIR, shot["name"]);
}

// The comparison page of two saved sessions (tests/gui/scripts/fleet-compare.txt): three labelled
// plots with a line per condition and the headline numbers, against tests/golden/fleet-comparison.png.
TEST(FleetGoldens, ComparisonPage) {
  const apprentice::gui::testing::RunResult r =
      apprentice::gui::testing::RunScript("fleet-compare.txt", "fleet-compare", "", "--headless", "1024x768");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  ASSERT_EQ(r.report["screenshots"].size(), 1u);
  const nlohmann::json& shot = r.report["screenshots"][0];
  apprentice::gui::testing::ExpectMatchesGolden(shot["file"], APPRENTICE_GOLDEN_DIR, shot["name"]);
}

}  // namespace
