// Workbench pieces that need no GL context: the script parser, image comparison, the plan worker.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "gui/desktop_chooser.h"
#include "gui/file_browser.h"
#include "gui/image_io.h"
#include "tasks/gridworld/plan_worker.h"
#include "gui/render/camera.h"
#include "gui/script.h"
#include "tests/gui/gridworld_of.h"
#include "tasks/gridworld/gridworld.h"

namespace apprentice::gui {
namespace {

TEST(Script, ParsesWordsQuotesAndComments) {
  auto lines = ParseScript("# comment\n\nopen preset toy-navigation  # trailing\ntext \"a b\\\"c\"\n", "s.txt");
  ASSERT_TRUE(lines.ok());
  ASSERT_EQ(lines->size(), 2u);
  EXPECT_EQ((*lines)[0].number, 3);
  EXPECT_EQ((*lines)[0].words, (std::vector<std::string>{"open", "preset", "toy-navigation"}));
  EXPECT_EQ((*lines)[1].words[1], "a b\"c");
  auto bad = ParseScript("ok\ntext \"open\n", "s.txt");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("s.txt:2"), std::string::npos);
}

// the workbench's own file chooser without ImGui: listing, filter, navigation, Open and Save
TEST(FileBrowser, ListsFoldersFirstFiltersByEndingAndAsksBeforeReplacing) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / "file-browser-unit";
  fs::remove_all(dir);
  fs::create_directories(dir / "zeta");
  fs::create_directories(dir / "alpha");
  for (const char* name : {"b.json", "a.demos.JSON", "c.txt", ".hidden.json"}) std::ofstream(dir / name) << "{}";
  FileBrowser b;
  b.Begin({FileBrowser::Mode::kOpen, {".json"}, dir.string(), {}});
  ASSERT_EQ(b.folder(), fs::weakly_canonical(dir).string());
  std::vector<std::string> names;
  for (const FileEntry& e : b.entries()) names.push_back(e.name + (e.folder ? "/" : ""));
  EXPECT_EQ(names, (std::vector<std::string>{"alpha/", "zeta/", "a.demos.JSON", "b.json"}));
  b.Move(+1);  // the first entry: a folder; Enter opens it
  EXPECT_EQ(b.field(), "alpha/");
  EXPECT_FALSE(b.Enter().has_value());
  EXPECT_EQ(fs::path(b.folder()).filename(), "alpha");
  ASSERT_TRUE(b.Parent().ok());
  b.SetField("missing.json");
  EXPECT_FALSE(b.Enter().has_value());
  EXPECT_NE(b.error().find("no file"), std::string::npos);
  b.Select(3);
  EXPECT_EQ(b.Enter(), (fs::weakly_canonical(dir) / "b.json").string());
  // Save: a new name is the answer at once, an existing file only after ConfirmReplace
  b.Begin({FileBrowser::Mode::kSave, {".json"}, (dir / "new.json").string(), {}});
  EXPECT_EQ(b.field(), "new.json");
  EXPECT_EQ(b.Enter(), (fs::weakly_canonical(dir) / "new.json").string());
  b.SetField("b.json");
  EXPECT_FALSE(b.Enter().has_value());
  EXPECT_EQ(b.replacing(), (fs::weakly_canonical(dir) / "b.json").string());
  b.CancelReplace();
  EXPECT_TRUE(b.replacing().empty());
  EXPECT_FALSE(b.Enter().has_value());
  EXPECT_EQ(b.ConfirmReplace(), (fs::weakly_canonical(dir) / "b.json").string());
  fs::remove_all(dir);
}

TEST(DesktopChooser, ZenityArgumentsFilterSaveAndStart) {
  const std::vector<std::string> args = ZenityArguments("Save scenario as", true, {".json", ".osm"}, "/tmp/x.json");
  EXPECT_EQ(args, (std::vector<std::string>{"zenity", "--file-selection", "--title=Save scenario as", "--save",
                                            "--confirm-overwrite", "--filename=/tmp/x.json",
                                            "--file-filter=*.json *.osm | *.json *.osm", "--file-filter=All files | *"}));
}

TEST(Script, Percentiles) {
  std::vector<double> ms;
  for (int i = 1; i <= 100; ++i) ms.push_back(i);
  double median, p99, max;
  Percentiles(ms, &median, &p99, &max);
  EXPECT_EQ(median, 50);
  EXPECT_EQ(p99, 99);
  EXPECT_EQ(max, 100);
}

TEST(Camera, RoundTripsAndZoomsAroundTheCursor) {
  Camera2D c;
  c.viewport = {10, 20, 800, 600};
  c.Fit({0, 0}, {10, 7}, 20);
  const Vec2 s = c.WorldToScreen({3, 4});
  const Vec2 w = c.ScreenToWorld(s);
  EXPECT_NEAR(w.x, 3, 1e-4);
  EXPECT_NEAR(w.y, 4, 1e-4);
  EXPECT_GT(c.WorldToScreen({0, 0}).y, c.WorldToScreen({0, 7}).y);  // y up in the world
  c.ZoomAt(s, 2.0f);
  const Vec2 after = c.ScreenToWorld(s);
  EXPECT_NEAR(after.x, 3, 1e-4);
  EXPECT_NEAR(after.y, 4, 1e-4);
  c.FitWithMargins({0, 0}, {10, 10}, 0, 100, 0, 0);
  EXPECT_NEAR(c.WorldToScreen({0, 10}).y, 120, 1e-3);  // the top margin is kept free
}

TEST(Images, CompareCountsPixelsOverTheThreshold) {
  Image a;
  a.width = 4, a.height = 2;
  a.rgba.assign(32, 100);
  Image b = a;
  b.rgba[0] = 110;  // within 16
  b.rgba[4 * 5 + 2] = 200;
  const ImageDiff d = CompareImages(a, b, 16);
  EXPECT_TRUE(d.same_size);
  EXPECT_EQ(d.differing, 1);
  EXPECT_DOUBLE_EQ(d.fraction, 1.0 / 8);
  EXPECT_EQ(d.max_difference, 100);
  EXPECT_EQ(d.diff.rgba[4 * 5], 255);  // magenta marks it
  Image c = a;
  c.width = 2, c.height = 4;  // same bytes, other shape
  EXPECT_FALSE(CompareImages(a, c, 16).same_size);
  EXPECT_DOUBLE_EQ(CompareImages(a, c, 16).fraction, 1.0);
}

TEST(PlanWorker, PublishesTheNewestRequestAndStopsQuickly) {
  auto world = tasks::gridworld::AbbeelNgWorld(1, 64, 8);
  auto mdp = std::make_shared<const engine::TabularMdp>(*tasks::gridworld::BuildMdp(world));
  const auto t0 = std::chrono::steady_clock::now();
  {
    gw::PlanWorker worker;
    worker.Request(mdp, world.true_weights);
    const uint64_t last = worker.Request(mdp, world.true_weights * 2.0);  // supersedes the first
    ASSERT_TRUE(worker.WaitFor(last, std::chrono::seconds(60)));
    auto plan = worker.Latest();
    ASSERT_TRUE(plan);
    EXPECT_EQ(plan->request, last);
    EXPECT_TRUE(plan->converged);
    EXPECT_EQ(plan->values.size(), world.NumCells());
    EXPECT_DOUBLE_EQ(plan->weights[0], world.true_weights[0] * 2.0);
    worker.Request(mdp, world.true_weights * 3.0);  // still solving when destroyed
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
}

TEST(PlanWorker, RejectsMismatchedWeights) {
  auto world = tasks::gridworld::ToyNavigationWorld();
  auto mdp = std::make_shared<const engine::TabularMdp>(*tasks::gridworld::BuildMdp(world));
  gw::PlanWorker worker;
  const uint64_t id = worker.Request(mdp, Eigen::VectorXd::Zero(2));
  ASSERT_TRUE(worker.WaitFor(id, std::chrono::seconds(10)));
  EXPECT_NE(worker.Latest()->status, "ok");
}

}  // namespace
}  // namespace apprentice::gui
