// The road-network task through the real executable (headless EGL): learned cost colours with
// predicted routes, and the destination posterior of a trip being demonstrated, each against
// tests/golden/routes-*.png; the report's routes section. Tolerance and golden updates: golden.h.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "golden.h"
#include "run_script.h"

namespace {

using apprentice::gui::testing::RunResult;
using apprentice::gui::testing::RunScript;
using nlohmann::json;

TEST(RoutesGoldens, PredictedRoutesAndDestinationPosterior) {
  const RunResult r = RunScript("goldens-routes.txt", "goldens-routes", "", "--headless", "1024x768");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  ASSERT_EQ(r.report["screenshots"].size(), 2u);
  for (const json& shot : r.report["screenshots"])
    apprentice::gui::testing::ExpectMatchesGolden(shot["file"], APPRENTICE_GOLDEN_DIR, shot["name"]);
  const json& h = r.report["routes"];
  ASSERT_TRUE(h.is_object()) << r.report.dump(2);
  EXPECT_EQ(h["weights"], "routes-maxent (learned)");
  EXPECT_EQ(h["trips"], 400);
  // the posterior of the demonstrated trip: a distribution over the 16 drop-offs
  double sum = 0.0;
  for (const json& d : h["destination_posterior"]) sum += d["p"].get<double>();
  EXPECT_NEAR(sum, 1.0, 1e-9);
  EXPECT_GT(h["demonstrating"].size(), 2u);
}

TEST(RoutesGoldens, DrawnCityWithADemonstratedTrip) {
  const RunResult r = RunScript("golden-routes-drawn.txt", "golden-routes-drawn", "", "--headless", "1024x768");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  ASSERT_EQ(r.report["screenshots"].size(), 1u);
  const json& shot = r.report["screenshots"][0];
  apprentice::gui::testing::ExpectMatchesGolden(shot["file"], APPRENTICE_GOLDEN_DIR, shot["name"]);
  const json& h = r.report["routes"];
  ASSERT_TRUE(h.is_object()) << r.report.dump(2);
  EXPECT_EQ(h["intersections"], 9);
  EXPECT_EQ(h["roads"], 22);  // ten two-way streets and two one-way ones
  EXPECT_EQ(h["trips"], 1);
}

}  // namespace
