// The highway task through the real executable (headless EGL): a demonstration replayed and two
// learned drivers, each screenshot against tests/golden/highway-*.png, and the report's highway
// section. Tolerance and golden updates: golden.h.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "golden.h"
#include "run_script.h"

namespace {

using apprentice::gui::testing::RunResult;
using apprentice::gui::testing::RunScript;
using nlohmann::json;

TEST(HighwayGoldens, DemonstrationAndTwoLearnedDriversMatchTheirGoldens) {
  const RunResult r = RunScript("goldens-highway.txt", "goldens-highway");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  ASSERT_EQ(r.report["screenshots"].size(), 3u);
  for (const json& shot : r.report["screenshots"])
    apprentice::gui::testing::ExpectMatchesGolden(shot["file"], APPRENTICE_GOLDEN_DIR, shot["name"]);
  const json& h = r.report["highway"];
  ASSERT_TRUE(h.is_object()) << r.report.dump(2);
  EXPECT_EQ(h["mode"], "learned");
  EXPECT_GE(h["drive"]["steps"].get<int>(), 300);  // highway-advance 300, then a frame or two at 10 steps/s
  EXPECT_EQ(h["demonstrations"][0]["driver"], "nasty");
  // the two learned drivers keep their styles over their 30 s: nice hits nothing, nasty several cars
  const json& shots = r.report["screenshots"];
  EXPECT_EQ(shots[1]["state"]["highway"]["drive"]["collisions"], 0) << shots[1]["state"].dump();
  EXPECT_GE(shots[2]["state"]["highway"]["drive"]["collisions"].get<int>(), 3) << shots[2]["state"].dump();
}

}  // namespace
