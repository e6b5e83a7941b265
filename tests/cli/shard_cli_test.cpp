// End-to-end tests of `--shard K/N` and `apprentice merge` (issue 18, docs/sweeps.md): the merge of
// a sweep's shards writes what the unsharded run writes, and refuses shards that are not one sweep.

#include <gtest/gtest.h>

#include "cli_test_helpers.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace {

namespace fs = std::filesystem;

using apprentice::cli_test::ExecResult;
using apprentice::cli_test::Slurp;

// fig3_distance.csv without its last column (planner_seconds: wall time, differs between any two runs)
std::string WithoutLastColumn(const std::string& csv) {
  std::stringstream in(csv);
  std::string out;
  for (std::string line; std::getline(in, line);) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

// a tiny sweep: 3 worlds of 8 x 8, 3 worlds for Fig. 3 and 2 for Fig. 4 (so world 2 does less work)
constexpr const char* kSweep =
    "reproduce abbeel-ng --size 8 --macro 4 --runs 3 --iterations 3 --trajectories 1,4 --fig4-runs 2";

class ShardCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("apprentice_shard_cli_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  ExecResult Exec(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = std::string("cd '") + dir_.string() + "' && '" + APPRENTICE_EXE + "' " + args + " > '" +
                            out.string() + "' 2> '" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(out), Slurp(err)};
  }
  void Shard(const std::string& kn, const std::string& out, const std::string& extra = "") {
    const ExecResult r = Exec(std::string(kSweep) + extra + " --shard " + kn + " --out " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_TRUE(fs::exists(dir_ / out / "shard.json")) << out;
  }

  fs::path dir_;
};

TEST_F(ShardCli, MergeOfTwoShardsWritesWhatTheUnshardedRunWrites) {
  const ExecResult whole = Exec(std::string(kSweep) + " --out whole");
  ASSERT_EQ(whole.code, 0) << whole.err;
  Shard("1/2", "s1");
  Shard("2/2", "s2");
  // round-robin: shard 1/2 ran worlds 0 and 2, shard 2/2 world 1
  const auto m1 = nlohmann::json::parse(Slurp(dir_ / "s1" / "shard.json"));
  EXPECT_EQ(m1["items"], nlohmann::json::array({0, 2}));
  EXPECT_EQ(m1["item_count"], 3);
  EXPECT_EQ(m1["sweep"]["command"], "reproduce abbeel-ng");
  EXPECT_FALSE(m1["sweep"]["arguments"].contains("shard"));
  EXPECT_FALSE(fs::exists(dir_ / "s1" / "summary.json"));  // a shard alone has no means
  const ExecResult merged = Exec("merge --out merged s2 s1");  // any order
  ASSERT_EQ(merged.code, 0) << merged.err;

  for (const char* f : {"fig4_value_ratio.csv", "fig3_mean.csv", "fig4_mean.csv"})
    EXPECT_EQ(Slurp(dir_ / "merged" / f), Slurp(dir_ / "whole" / f)) << f;
  const std::string fig3 = Slurp(dir_ / "merged" / "fig3_distance.csv");
  EXPECT_EQ(WithoutLastColumn(fig3), WithoutLastColumn(Slurp(dir_ / "whole" / "fig3_distance.csv")));
  EXPECT_NE(fig3.find("\nmax-margin,2,"), std::string::npos);  // world 2 came from shard 1/2
  for (const char* png : {"fig3.png", "fig4.png"})
    EXPECT_EQ(Slurp(dir_ / "merged" / png), Slurp(dir_ / "whole" / png)) << png;
  auto a = nlohmann::json::parse(Slurp(dir_ / "whole" / "summary.json"));
  auto b = nlohmann::json::parse(Slurp(dir_ / "merged" / "summary.json"));
  ASSERT_EQ(b["fig3"].size(), 4u);   // iterations 0..3
  ASSERT_EQ(b["fig4"].size(), 2u);   // m = 1, 4
  EXPECT_GT(double(b["fig3"][1]["projection_t_se"]), 0.0);  // a standard error over 3 worlds, not 1
  a.erase("seconds");
  b.erase("seconds");
  EXPECT_EQ(a, b);  // the same means and standard errors, to the last bit
}

TEST_F(ShardCli, MergeRefusesAMissingOrRepeatedShardOrAnotherSweep) {
  Shard("1/3", "s1");
  Shard("2/3", "s2");
  Shard("3/3", "s3");
  Shard("3/3", "other", " --seed 5");

  ExecResult r = Exec("merge --out m s1 s3");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("shard 2/3 missing"), std::string::npos) << r.err;
  r = Exec("merge --out m s1 s2 s3 s2");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("shard 2/3 given twice: s2/shard.json and s2/shard.json"), std::string::npos) << r.err;
  r = Exec("merge --out m s1 s2 other");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("other/shard.json: a different sweep"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("seed"), std::string::npos) << r.err;
  r = Exec("merge --out m s1 s2 whole");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("whole/shard.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "m" / "summary.json"));

  // a shard whose rows belong to another shard's worlds (a copied file) is named with its line
  fs::copy_file(dir_ / "s1" / "fig4_value_ratio.csv", dir_ / "s2" / "fig4_value_ratio.csv",
                fs::copy_options::overwrite_existing);
  r = Exec("merge --out m s1 s2 s3");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("s2/fig4_value_ratio.csv:2: run 0 is not one of shard 2/3's worlds"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "m" / "summary.json"));
}

TEST_F(ShardCli, BadShardValuesAreRefused) {
  for (const char* bad : {"3/2", "0/2", "2", "a/b", "1/0", "-1/2", "1/2x", "/2"}) {
    const ExecResult r = Exec(std::string(kSweep) + " --shard " + bad + " --out o");
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_NE(r.err.find(std::string("--shard: expected K/N with 1 ≤ K ≤ N")), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(std::string("got '") + bad + "'"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "o" / "shard.json"));
}

}  // namespace
