// Issue 20: the lecture's window sizes (1024×768, 1280×800, 1920×1080) at every text size (1×, 1.5×,
// 2×), in Present mode and with the side panel, through the real executable: the geometry of each
// frame from report.json's "layouts" (script `layout NAME`), asserted here — the scene keeps its
// share of the window and the world its share of the scene, nothing lies outside the window, the
// scene, the panel and the plots do not overlap, Teach's banner and the caption are whole — and two
// goldens at 1024×768 2×, the tightest case.

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "golden.h"
#include "run_script.h"

using nlohmann::json;

namespace {

using apprentice::gui::testing::RunResult;
using apprentice::gui::testing::RunScript;

struct Rect {
  double x = 0, y = 0, w = 0, h = 0;
  double Area() const { return w * h; }
};

Rect RectOf(const json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>(), j[3].get<double>()}; }

constexpr double kSlack = 1.5;  // pixels of rounding

bool Inside(const Rect& inner, const Rect& outer) {
  return inner.x >= outer.x - kSlack && inner.y >= outer.y - kSlack && inner.x + inner.w <= outer.x + outer.w + kSlack &&
         inner.y + inner.h <= outer.y + outer.h + kSlack;
}

double OverlapArea(const Rect& a, const Rect& b) {
  const double w = std::min(a.x + a.w, b.x + b.w) - std::max(a.x, b.x);
  const double h = std::min(a.y + a.h, b.y + b.h) - std::max(a.y, b.y);
  return w > kSlack && h > kSlack ? w * h : 0.0;
}

// The shares asserted: the scene's pane of the window, the world's box of the window
constexpr double kPresentSceneShare = 0.40, kPanelSceneShare = 0.30;
constexpr double kPresentWorldShare = 0.10, kPanelWorldShare = 0.10;  // main: 1 % and 0.002 % at 1024×768 2×

TEST(Layout, TheSceneKeepsItsShareAtEveryWindowAndTextSize) {
  const RunResult r = RunScript("layout-text-sizes.txt", "layout-text-sizes");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  const json& layouts = r.report["layouts"];
  ASSERT_EQ(layouts.size(), 18u) << "3 window sizes × 3 text sizes × 2 modes";
  for (const json& entry : layouts) {
    const std::string name = entry["name"];
    SCOPED_TRACE(name);
    const json& g = entry["layout"];
    EXPECT_TRUE(g["problems"].empty()) << g["problems"].dump();
    const bool present = g["present"].get<bool>();
    ASSERT_EQ(present, name.rfind("present", 0) == 0);
    const Rect window = RectOf(g["window"]), pane = RectOf(g["scene_pane"]), scene = RectOf(g["scene"]),
               world = RectOf(g["world"]);
    // the scene's share of the window, and the world's: a teacher projects the world, not the overlays
    EXPECT_GE(scene.Area(), (present ? kPresentSceneShare : kPanelSceneShare) * window.Area())
        << "scene " << g["scene"].dump() << " in " << g["window"].dump();
    EXPECT_GE(world.Area(), (present ? kPresentWorldShare : kPanelWorldShare) * window.Area())
        << "world " << g["world"].dump() << " in " << g["window"].dump();
    EXPECT_GE(std::min(world.w, world.h), 6.0 * g["scene_font"].get<double>()) << "world " << g["world"].dump();
    // nothing outside the window; the world, the caption and the banner whole inside the scene
    std::vector<std::pair<std::string, Rect>> parts{{"scene_pane", pane}, {"scene", scene}};
    for (const char* key : {"panel", "plots_column"})
      if (!g[key].is_null()) parts.push_back({key, RectOf(g[key])});
    for (size_t k = 0; k < g["plots"].size(); ++k)
      if (!g["plots"][k].is_null()) parts.push_back({"plot " + std::to_string(k), RectOf(g["plots"][k])});
    for (const auto& [what, rect] : parts) EXPECT_TRUE(Inside(rect, window)) << what << " outside the window";
    ASSERT_FALSE(g["banner"].is_null()) << "Teach is on: its banner shows";
    const Rect banner = RectOf(g["banner"]), caption = RectOf(g["caption"]);
    for (const auto& [what, rect] : {std::pair{"world", world}, {"banner", banner}, {"caption", caption}})
      EXPECT_TRUE(Inside(rect, scene)) << what << " " << json::array({rect.x, rect.y, rect.w, rect.h}).dump()
                                       << " not whole in the scene " << g["scene"].dump();
    // the overlays above the world, the legend under it: none covers it
    EXPECT_EQ(OverlapArea(banner, world), 0.0) << "the banner covers the world";
    EXPECT_EQ(OverlapArea(caption, world), 0.0) << "the caption covers the world";
    if (!g["legend"].is_null()) {
      EXPECT_EQ(OverlapArea(RectOf(g["legend"]), world), 0.0) << "the legend covers the world";
    }
    // the scene, the side panel or the plot column, and the plots do not overlap
    if (present) {
      ASSERT_TRUE(g["panel"].is_null());
      ASSERT_FALSE(g["plots_column"].is_null());
      EXPECT_EQ(OverlapArea(pane, RectOf(g["plots_column"])), 0.0);
      ASSERT_EQ(g["plots"].size(), 2u) << "the feature space and the convergence curve";
      std::vector<Rect> plots;
      for (const json& p : g["plots"])
        if (!p.is_null()) plots.push_back(RectOf(p));
      EXPECT_FALSE(plots.empty()) << "no plot in view";
      for (size_t i = 0; i < plots.size(); ++i) {
        EXPECT_EQ(OverlapArea(plots[i], pane), 0.0) << "plot " << i << " over the scene";
        for (size_t j = i + 1; j < plots.size(); ++j) EXPECT_EQ(OverlapArea(plots[i], plots[j]), 0.0) << "plots " << i << ", " << j;
      }
    } else {
      ASSERT_FALSE(g["panel"].is_null());
      EXPECT_TRUE(g["plots_column"].is_null());
      EXPECT_EQ(OverlapArea(pane, RectOf(g["panel"])), 0.0);
    }
  }
  ASSERT_EQ(r.report["screenshots"].size(), 2u);
  for (const json& shot : r.report["screenshots"])
    apprentice::gui::testing::ExpectMatchesGolden(shot["file"], APPRENTICE_GOLDEN_DIR, shot["name"]);
}

}  // namespace

namespace {

TEST(Layout, ALongStatusMessageEndsInAnEllipsis) {
  const RunResult r = RunScript("layout-status-bar.txt", "layout-status-bar");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  // the message itself stays whole (the report has it); only the bar shows it shortened
  const std::string message = r.report["message"];
  EXPECT_EQ(message.rfind("crossing with the learned (hal, 5 iterations on training-lecture) weights: ", 0), 0u) << message;
  EXPECT_GT(message.size(), 110u) << message;  // longer than the bar holds at 1024 px
}

}  // namespace

namespace {

TEST(Layout, TheTerrainPanelFitsWithTwiceTheText) {
  const RunResult r = RunScript("layout-terrain-2x.txt", "layout-terrain-2x");
  EXPECT_EQ(r.rc, 0) << r.stderr_text;  // each tab's `expect layout fits`
}

}  // namespace
