// The terrain subcommands through the real executable: help, exit codes on bad input, and
// `terrain-generate` reproducing the shipped assets byte for byte.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string out, err;
};

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

CliRun Apprentice(const std::string& args) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("terrain_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cmd = std::string(APPRENTICE_EXE) + " " + args + " > " + (dir / "out").string() + " 2> " + (dir / "err").string();
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = Slurp(dir / "out");
  r.err = Slurp(dir / "err");
  return r;
}

TEST(TerrainCli, HelpAndBadInput) {
  for (const char* c : {"terrain-generate", "terrain-learn", "terrain-evaluate", "terrain-convert"}) {
    const CliRun r = Apprentice(std::string(c) + " --help");
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_NE(r.out.find("usage: apprentice"), std::string::npos) << c;
  }
  CliRun r = Apprentice("terrain-learn --terrain /nonexistent/board.json");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/nonexistent/board.json"), std::string::npos) << r.err;
  r = Apprentice("terrain-learn --variant sideways --assets " APPRENTICE_ASSETS_DIR "/terrain");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("hierarchical"), std::string::npos) << r.err;
  r = Apprentice("terrain-convert --in " APPRENTICE_ASSETS_DIR "/terrain/training-demo.json --out /tmp/x.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/format"), std::string::npos) << r.err;
}

TEST(TerrainCli, GenerateReproducesTheShippedAssets) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("terrain_gen_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const CliRun r = Apprentice("terrain-generate --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  int files = 0;
  for (const auto& entry : fs::directory_iterator(APPRENTICE_ASSETS_DIR "/terrain")) {
    if (entry.path().extension() != ".json") continue;
    ++files;
    EXPECT_EQ(Slurp(dir / entry.path().filename()), Slurp(entry.path())) << entry.path();
  }
  EXPECT_EQ(files, 9);  // seven terrains and the two training boards' demonstrations
}

TEST(TerrainCli, EvaluateSumsSeveralRunsOfAProtocol) {
  const CliRun r = Apprentice("terrain-evaluate --seeds 2 --iterations 5 --assets " APPRENTICE_ASSETS_DIR "/terrain");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["protocol"], "lecture");
  EXPECT_EQ(doc["seeds"], 2);
  ASSERT_EQ(doc["runs"].size(), 2u);
  EXPECT_EQ(doc["runs"][1]["labels"], 20);
  ASSERT_EQ(doc["rows"].size(), 20u);  // five test terrains × four variants
  for (const auto& row : doc["rows"]) EXPECT_EQ(row["crossings"], 10);  // 5 pairs × 2 runs
  EXPECT_NE(r.err.find("runs that crossed 5/5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2 runs (seeds 1..2)"), std::string::npos) << r.err;
  // the two runs learned on two different boards
  EXPECT_NE(doc["runs"][0]["weights"]["hierarchical"], doc["runs"][1]["weights"]["hierarchical"]);
  const CliRun bad = Apprentice("terrain-evaluate --protocol sideways");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("lecture, worst-labels"), std::string::npos) << bad.err;
  EXPECT_EQ(Apprentice("terrain-evaluate --body-weight 0 --footstep-weight 0").code, 2);
}

TEST(TerrainCli, LearnPrintsWeightsAndHistory) {
  const CliRun r = Apprentice("terrain-learn --iterations 5 --assets " APPRENTICE_ASSETS_DIR "/terrain");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"apprentice.weights\""), std::string::npos);
  EXPECT_NE(r.out.find("\"footstep_hinge\""), std::string::npos);
  EXPECT_NE(r.out.find("\"edge_d4\""), std::string::npos);
}

}  // namespace
