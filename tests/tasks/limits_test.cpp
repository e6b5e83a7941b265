// Issue 19, item 6: valid-looking files too large to work on are refused before the work that
// grows with them, with the file, the JSON place and the limit (docs/file-formats.md, Limits).
// The files are the seed corpora of the fuzz harnesses (fuzz/corpus/, fuzz/make_corpus.py).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "engine/json_io.h"
#include "tasks/gridworld/gridworld.h"
#include "tasks/parking_lot/car.h"
#include "tasks/parking_lot/lot.h"
#include "tasks/terrain/demonstration.h"
#include "tasks/terrain/session.h"
#include "tasks/terrain/terrain.h"

namespace apprentice {
namespace {

namespace fs = std::filesystem;
namespace pk = tasks::parking;
namespace gw = tasks::gridworld;
namespace tr = tasks::terrain;

const std::string kCorpus = APPRENTICE_SOURCE_DIR "/fuzz/corpus/";
const std::string kAssets = APPRENTICE_ASSETS_DIR;

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Limits, ParkingLotCountsAndExtentAreCheckedFirst) {
  const std::string boxes = kCorpus + "parking_lot/issue19-501-boxes.json";
  Result<pk::Lot> lot = pk::LoadLot(boxes);
  ASSERT_FALSE(lot.ok());
  EXPECT_EQ(lot.error().message,
            boxes + ": at /lot/obstacles: 501 obstacles, more than the limit of 500 (docs/file-formats.md, Limits)");
  const std::string ring = kCorpus + "parking_lot/issue19-300-vertex-boundary.json";
  lot = pk::LoadLot(ring);
  ASSERT_FALSE(lot.ok());
  EXPECT_NE(lot.error().message.find(ring + ": at /lot/boundary: 300 boundary vertices, more than the limit of 256"),
            std::string::npos)
      << lot.error().message;
  // a boundary at ±1e308 m: its clearance field would have 1e300 cells (and a cast to int overflowed)
  lot = pk::LoadLot(kCorpus + "parking_lot/issue19-1e308-boundary.json");
  ASSERT_FALSE(lot.ok());
  EXPECT_NE(lot.error().message.find("at /lot: boundary: the lot spans"), std::string::npos) << lot.error().message;
  EXPECT_NE(lot.error().message.find("more than the limit of 500 m a side"), std::string::npos) << lot.error().message;
}

// a 4096² world (16.8 M states) took 7 GB and did not finish value iteration in 12 min; 1024²
// solves exactly in minutes (docs/solvers.md), so a scenario holds at most 2²⁰ cells
TEST(Limits, AGridworldHoldsAtMostAMillionCells) {
  const fs::path dir = fs::path(::testing::TempDir()) / "limits_gridworld";
  fs::create_directories(dir);
  gw::GridWorld world;
  world.name = "wide";
  world.width = 1024;
  world.height = 1024;
  ASSERT_TRUE(world.Validate().ok());
  world.width = 2048;
  world.height = 513;
  world.terrain.assign(static_cast<size_t>(world.width) * world.height, 0);
  ASSERT_FALSE(world.Validate().ok());
  EXPECT_EQ(world.Validate().error().message, "the grid has 2048 × 513 cells, more than the limit of 1048576 (1024 × 1024)");
  // a file that says so is refused before its 1 M terrain entries are read
  const std::string path = (dir / "2048x513.json").string();
  {
    std::ofstream out(path);
    out << R"({"format": "apprentice.scenario", "version": 1, "task": "gridworld", "world": {"width": 2048, "height": 513, "actions": 4, "slip": 0, "gamma": 0.9, "terrains": [{"name": "grass"}], "terrain": []}})";
  }
  Result<gw::GridWorld> loaded = gw::LoadScenario(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.error().message,
            path + ": at /world: 2048 × 513 cells, more than the limit of 1048576 (1024 × 1024; docs/file-formats.md, Limits)");
  // 4096 × 256 has 2²⁰ cells: a long corridor is as large as a square
  world.width = 4096;
  world.height = 256;
  world.terrain.assign(static_cast<size_t>(world.width) * world.height, 0);
  EXPECT_TRUE(world.Validate().ok()) << world.Validate().error().message;
}

TEST(Limits, AnEditedLotPastTheLimitsIsRefusedQuickly) {
  Result<pk::Lot> shipped = pk::LoadLot(kAssets + "/parking_lot/training.json");
  ASSERT_TRUE(shipped.ok()) << shipped.error().message;
  pk::Lot lot = *shipped;
  // 20,000 boundary vertices froze the open for 13.6 s (a quadratic simplicity check, then
  // cells × vertices for the clearance field)
  lot.boundary.clear();
  for (int k = 0; k < 20000; ++k)
    lot.boundary.push_back(pk::Vec2(20 + 30 * std::cos(k * 2 * M_PI / 20000), 15 + 30 * std::sin(k * 2 * M_PI / 20000)));
  const auto t0 = std::chrono::steady_clock::now();
  Status st = lot.Validate();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message, "boundary vertices: 20000 is more than the limit of 256 (docs/file-formats.md, Limits)");
  EXPECT_LT(SecondsSince(t0), 1.0);
  // 50,000 small boxes blocked the open for > 20 s
  lot = *shipped;
  lot.obstacles.assign(50000, lot.obstacles.front());
  st = lot.Validate();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message, "obstacles: 50000 is more than the limit of 500 (docs/file-formats.md, Limits)");
  // at the limit the lot is still usable: 500 small boxes away from the start and goals
  lot = *shipped;
  pk::Obstacle small = lot.obstacles.front();
  small.shape = pk::Obstacle::Shape::kBox;
  small.box.length = small.box.width = 0.05;
  lot.obstacles.clear();
  for (int k = 0; k < 500; ++k) {
    small.box.center = pk::Vec2(0.3 + 0.07 * (k % 25), 0.3 + 0.07 * (k / 25));
    lot.obstacles.push_back(small);
  }
  EXPECT_TRUE(lot.Validate().ok()) << lot.Validate().error().message;
}

TEST(Limits, ParkingDemonstrationCounts) {
  Result<pk::Lot> lot = pk::LoadLot(kAssets + "/parking_lot/training.json");
  ASSERT_TRUE(lot.ok());
  engine::Json doc = engine::Json::parse(Slurp(kAssets + "/parking_lot/demos-sloppy.json"));
  engine::Json one = doc["demonstrations"][0];
  one["samples"] = engine::Json::array({one["samples"][0], one["samples"][1]});  // a small file
  doc["demonstrations"] = engine::Json::array();
  for (size_t k = 0; k <= pk::kMaxDemonstrations; ++k) doc["demonstrations"].push_back(one);
  const std::string path = (fs::temp_directory_path() / "apprentice-limits-demos.json").string();
  ASSERT_TRUE(engine::SaveJson(path, doc).ok());
  auto demos = pk::LoadDemonstrations(path, *lot);
  fs::remove(path);
  ASSERT_FALSE(demos.ok());
  EXPECT_NE(demos.error().message.find("at /demonstrations: 1001 demonstrations, more than the limit of 1000"),
            std::string::npos)
      << demos.error().message;
}

TEST(Limits, GridworldDemonstrationCounts) {
  const std::string many = kCorpus + "gridworld_demonstrations/issue19-10001-demonstrations.json";
  std::string warning;
  auto demos = gw::LoadDemonstrations(many, gw::ToyNavigationWorld(), &warning);
  ASSERT_FALSE(demos.ok());
  EXPECT_EQ(demos.error().message,
            many + ": at /demonstrations: 10001 demonstrations, more than the limit of 10000 (docs/file-formats.md, Limits)");
}

TEST(Limits, TerrainDemonstrationLabels) {
  // 100,000 labels took 1.7 GB; more than 10,000 are refused before one is read
  Result<tr::HeightMap> map = tr::LoadTerrain(kAssets + "/terrain/training.json");
  ASSERT_TRUE(map.ok()) << map.error().message;
  engine::Json doc = engine::Json::parse(Slurp(kAssets + "/terrain/training-demo.json"));
  const engine::Json label = doc["labels"][0];
  doc["labels"] = engine::Json::array();
  for (size_t k = 0; k <= tr::kMaxLabels; ++k) doc["labels"].push_back(label);
  auto demo = tr::ParseDemonstration(engine::DumpJson(doc), "many.json", *map);
  ASSERT_FALSE(demo.ok());
  EXPECT_EQ(demo.error().message,
            "many.json: at /labels: 10001 labels, more than the limit of 10000 (docs/file-formats.md, Limits)");
}

// numbers from a script word are range-checked before a cast to int (1e300 was undefined behaviour)
TEST(Limits, TerrainSkipCountIsCheckedBeforeTheCast) {
  std::unique_ptr<tasks::Task> task = tr::MakeTerrainTask();
  const tasks::CommandPaths paths{[](const std::string& p) { return p; }, [](const std::string& p) { return p; }};
  for (const char* n : {"1e300", "-5", "2.5", "nan", "2000000000"}) {
    std::optional<Status> s = task->Command({"terrain", "skip", n}, paths);
    ASSERT_TRUE(s.has_value());
    ASSERT_FALSE(s->ok()) << n;
    EXPECT_NE(s->error().message.find("must be an integer in [1, 100000]"), std::string::npos) << s->error().message;
  }
}

}  // namespace
}  // namespace apprentice
