// The helicopter through the real executable (headless EGL, 1024 × 768): the flip preset mid-flip,
// its five teacher flights aligned in time, the learned target, the receding iLQR flying live
// beside the best demonstration and the reward weights, against tests/golden/helicopter-flip.png;
// the aligned demonstrations as time plots against tests/golden/helicopter-aligned.png; the
// report's helicopter section. Tolerance and golden updates: golden.h.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "golden.h"
#include "run_script.h"

namespace {

using apprentice::gui::testing::RunResult;
using apprentice::gui::testing::RunScript;
using nlohmann::json;

TEST(HelicopterGoldens, AFlownFlipMatchesItsGolden) {
  const RunResult r = RunScript("goldens-helicopter.txt", "goldens-helicopter", "", "--headless", "1024x768");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  ASSERT_EQ(r.report["screenshots"].size(), 1u);
  for (const json& shot : r.report["screenshots"])
    apprentice::gui::testing::ExpectMatchesGolden(shot["file"], APPRENTICE_GOLDEN_DIR, shot["name"]);
  const json& h = r.report["helicopter"];
  ASSERT_TRUE(h.is_object()) << r.report.dump(2);
  EXPECT_EQ(h["manoeuvre"], "flip");
  EXPECT_EQ(h["flights"], 5);
  EXPECT_TRUE(h["tracking_rms"]["completed"].get<bool>());
  EXPECT_LT(h["tracking_rms"]["position_m"].get<double>(), 0.3);
  EXPECT_EQ(h["controller"], "receding-horizon iLQR on the learned model");
  EXPECT_GE(h["live_step"].get<int>(), 190) << "the controller flies live up to the replay's step";
}

TEST(HelicopterGoldens, TheAlignedDemonstrationsMatchTheirGolden) {
  const RunResult r = RunScript("goldens-helicopter-aligned.txt", "goldens-helicopter-aligned", "", "--headless", "1024x768");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  ASSERT_EQ(r.report["screenshots"].size(), 1u);
  for (const json& shot : r.report["screenshots"])
    apprentice::gui::testing::ExpectMatchesGolden(shot["file"], APPRENTICE_GOLDEN_DIR, shot["name"]);
  EXPECT_EQ(r.report["helicopter"]["view"], "aligned");
}

}  // namespace
