// End-to-end tests of `apprentice fleet` through the real executable: both conditions on the
// gridworld's fleet yard with the same seeds write a session per condition, the CSV and the
// comparison; bad arguments are usage errors (exit 2) that say what is wrong.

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

class FleetCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("apprentice_fleet_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  ExecResult Exec(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = "cd '" + dir_.string() + "' && '" + APPRENTICE_EXE + "' " + args + " > '" + out.string() +
                            "' 2> '" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(out), Slurp(err)};
  }
  fs::path dir_;
};

const std::string kYard = std::string("--task gridworld --world '") + APPRENTICE_ASSETS_DIR + "/gridworld/fleet-yard.json'";

TEST_F(FleetCli, BothConditionsWriteSessionsCsvAndComparison) {
  const ExecResult r = Exec("fleet " + kYard + " --condition both --robots 2 --minutes 0.5 --q-steps 50 --seed 3 --out out");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["format"], "apprentice.fleet_study");
  EXPECT_EQ(doc["simulated"], true);
  EXPECT_TRUE(doc["summary"].contains("robot-gated") && doc["summary"].contains("human-gated"));
  EXPECT_TRUE(doc.contains("robot_gated_vs_human_gated"));
  for (const char* f : {"session-robot-gated.json", "session-human-gated.json", "sessions.csv", "comparison.json", "study.json"})
    EXPECT_TRUE(fs::exists(dir_ / "out" / f)) << f;
  const nlohmann::json rg = nlohmann::json::parse(Slurp(dir_ / "out" / "session-robot-gated.json"));
  const nlohmann::json hg = nlohmann::json::parse(Slurp(dir_ / "out" / "session-human-gated.json"));
  EXPECT_EQ(rg["format"], "apprentice.fleet_session");
  EXPECT_EQ(rg["session"]["ticks"], 300);  // 0.5 simulated minutes at 10 Hz
  EXPECT_EQ(rg["session"]["robots"], 2);
  EXPECT_EQ(hg["session"]["requests"], 0);
  EXPECT_EQ(hg["session"]["idle_seconds"], 0.0);
  // both conditions start from the same demonstrations and first fit
  EXPECT_EQ(rg["session"]["fits"][0], hg["session"]["fits"][0]);
  const std::string csv = Slurp(dir_ / "out" / "sessions.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_NE(csv.find("\ngridworld,robot-gated,2,"), std::string::npos);
  EXPECT_NE(csv.find("\ngridworld,human-gated,2,"), std::string::npos);
}

// Sessions run on several threads (--threads); every file is the same as with one thread.
TEST_F(FleetCli, ResultsDoNotDependOnTheThreadCount) {
  const std::string study = "fleet " + kYard + " --condition both --users 2 --robots 2 --minutes 0.3 --q-steps 40 --seed 4";
  const ExecResult one = Exec(study + " --threads 1 --out one");
  ASSERT_EQ(one.code, 0) << one.err;
  const ExecResult three = Exec(study + " --threads 3 --out three");
  ASSERT_EQ(three.code, 0) << three.err;
  for (const char* f : {"sessions.csv", "session-robot-gated-1.json", "session-human-gated-1.json", "session-robot-gated-2.json",
                        "session-human-gated-2.json"}) {
    const std::string a = Slurp(dir_ / "one" / f), b = Slurp(dir_ / "three" / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, b) << f;
  }
  // the two people differ (their seeds): the comparison is not of copies
  EXPECT_NE(Slurp(dir_ / "one" / "session-robot-gated-1.json"), Slurp(dir_ / "one" / "session-robot-gated-2.json"));
}

TEST_F(FleetCli, BadArgumentsAreUsageErrors) {
  const auto expect_usage = [&](const std::string& args, const std::string& words) {
    const ExecResult r = Exec("fleet " + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << args << ": " << r.err;
  };
  // each run starts the executable (about a second): three cases only
  expect_usage(kYard + " --condition sideways --out o", "unknown condition \"sideways\" (robot-gated, human-gated, both)");
  expect_usage(kYard + " --condition both --robots 9 --out o", "robots");
  expect_usage(kYard + " --condition both --minutes 0 --out o", "--minutes must be in (0, 1440]");
}

}  // namespace
