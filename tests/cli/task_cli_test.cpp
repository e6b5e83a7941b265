// `apprentice learn|solve|evaluate --task ID` and the tasks' own commands in --help, through the
// real executable; the parking lot's μ_E is checked against a run the Task itself builds (what
// the workbench's Learn tab runs). Budgets are a few iterations: CI has two cores.

#include <gtest/gtest.h>

#include "cli_test_helpers.h"
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tasks/registry.h"

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

using apprentice::cli_test::kAssets;

using apprentice::cli_test::ExecResult;
using apprentice::cli_test::Slurp;
using apprentice::cli_test::CountLines;

class TaskCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("apprentice_task_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  ExecResult Exec(const std::string& args) const {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = std::string("cd '") + dir_.string() + "' && '" + APPRENTICE_EXE + "' " + args + " > '" +
                            out.string() + "' 2> '" + err.string() + "' </dev/null";
    const int status = std::system(cmd.c_str());
    ExecResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = Slurp(out);
    r.err = Slurp(err);
    return r;
  }

  // a non-zero exit `code`, one line on stderr naming `what`, nothing on stdout
  void ExpectError(const std::string& args, int code, const std::string& what) const {
    const ExecResult r = Exec(args);
    EXPECT_EQ(r.code, code) << args << ": " << r.err;
    EXPECT_EQ(CountLines(r.err, ""), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }

  fs::path dir_;
};

bool AllFinite(const Json& numbers) {
  return std::all_of(numbers.begin(), numbers.end(), [](const Json& x) { return std::isfinite(x.get<double>()); });
}

TEST_F(TaskCli, ParkingLotLearnsAsTheTaskBuildsItsRun) {
  const std::string demos = kAssets + "/parking_lot/demos-nice.json";
  const ExecResult r = Exec("learn --task parking-lot --demos " + demos + " --algo projection iterations=2 --out r.json");
  ASSERT_EQ(r.code, 0) << r.err;
  const Json doc = Json::parse(r.out);
  EXPECT_EQ(doc["format"], "apprentice.learning_result");
  EXPECT_EQ(doc["task"], "parking-lot");
  EXPECT_EQ(doc["algorithm"], "projection");
  EXPECT_EQ(doc["world"]["preset"], "training");  // the task's first preset
  EXPECT_EQ(doc["options"]["iterations"], 2);
  EXPECT_FALSE(doc.contains("gamma"));  // path features: no discounting
  const size_t records = doc["iterations"].size();
  EXPECT_GE(records, 2u);  // π(0) and up to two iterations (the stopping rule may end it sooner)
  EXPECT_LE(records, 3u);
  EXPECT_EQ(CountLines(r.err, "projection iteration"), static_cast<int>(records));
  for (const Json& rec : doc["iterations"]) EXPECT_TRUE(AllFinite(rec["weights"]));
  ASSERT_EQ(doc["final"]["weights"].size(), doc["feature_names"].size());
  EXPECT_TRUE(AllFinite(doc["final"]["weights"]));
  EXPECT_EQ(Json::parse(Slurp(dir_ / "r.json")), doc);  // --out holds what stdout shows

  // μ_E and the features exactly as the Task's own run (the workbench's Learn tab)
  const apprentice::tasks::TaskInfo* info = apprentice::tasks::FindTask("parking-lot");
  ASSERT_TRUE(info && info->make);
  auto task = info->make();
  ASSERT_TRUE(task->OpenDemonstrations(demos).ok());
  const std::vector<apprentice::learners::LearnerInfo> learners = task->Learners();
  const auto projection = std::find_if(learners.begin(), learners.end(), [](const auto& l) { return l.id == "projection"; });
  ASSERT_NE(projection, learners.end());
  auto built = task->BuildRun(*projection, {{"iterations", 2}});
  ASSERT_TRUE(built.ok()) << built.error().message;
  const apprentice::learners::LearnerRun& run = *built->run;
  EXPECT_EQ(doc["feature_names"].get<std::vector<std::string>>(), run.feature_names);
  const std::vector<double> mu = doc["mu_expert"].get<std::vector<double>>();
  ASSERT_EQ(mu.size(), static_cast<size_t>(run.mu_expert.size()));
  for (size_t k = 0; k < mu.size(); ++k) EXPECT_DOUBLE_EQ(mu[k], run.mu_expert[static_cast<Eigen::Index>(k)]) << k;
}

TEST_F(TaskCli, TerrainLearnsWithHal) {
  const ExecResult r = Exec("learn --task terrain --algo hal iterations=3");
  ASSERT_EQ(r.code, 0) << r.err;
  const Json doc = Json::parse(r.out);
  EXPECT_EQ(doc["task"], "terrain");
  EXPECT_EQ(doc["algorithm"], "hal");
  EXPECT_EQ(doc["iterations"].size(), 3u);
  EXPECT_EQ(CountLines(r.err, "hal iteration"), 3);
  EXPECT_EQ(doc["mu_expert"].size(), doc["feature_names"].size());
  EXPECT_TRUE(AllFinite(doc["mu_expert"]));
  EXPECT_TRUE(AllFinite(doc["final"]["weights"]));
  EXPECT_FALSE(fs::exists(dir_ / "r.json"));  // no --out: stdout only
}

TEST_F(TaskCli, BadTaskLearnerDemonstrationsOrParameterSayWhich) {
  ExpectError("learn --task submarine --algo projection", 2, "unknown --task \"submarine\" (gridworld, parking-lot, terrain, highway, routes, helicopter)");
  ExpectError("learn --task parking-lot --algo maxent", 2, "offers no learner \"maxent\" (projection, max-margin, mmp, bc, dagger");
  ExpectError("learn --task parking-lot --algo projection --demos " + (dir_ / "missing.json").string(), 1,
              (dir_ / "missing.json").string());
  ExpectError("learn --task parking-lot --algo projection", 1, "pass --demos FILE");
  ExpectError("learn --task terrain --algo hal bogus=1", 2, "hal has no parameter \"bogus\"");
  ExpectError("learn --task terrain --algo hal iterations=many", 2, "iterations");
  ExpectError("learn --task terrain --algo hal --preset nowhere", 2, "no preset \"nowhere\"");
  ExpectError("learn --task terrain --algo hal --iterations 3", 2, "name=value");
  ExpectError("learn --algo projection iterations=3", 2, "--task");  // the gridworld's learn takes --scenario
  ExpectError("learn --algo projection", 2, "missing --scenario");
}

TEST_F(TaskCli, SolveAndEvaluateNameTheTasksOwnCommands) {
  ExpectError("solve --task parking-lot", 2, "parking-learn");
  ExpectError("evaluate --task terrain", 2, "terrain-evaluate");
  ExpectError("solve --task nowhere", 2, "unknown --task");
  // the default task keeps its scenario commands, with or without --task
  const std::string toy = kAssets + "/gridworld/toy-navigation.json";
  const ExecResult plain = Exec("solve --scenario " + toy);
  const ExecResult named = Exec("solve --task " + apprentice::tasks::DefaultTask().id + " --scenario " + toy);
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_EQ(named.code, 0) << named.err;
  EXPECT_EQ(Json::parse(plain.out), Json::parse(named.out));
}

TEST_F(TaskCli, HelpListsEveryTasksCommands) {
  const ExecResult help = Exec("--help");
  ASSERT_EQ(help.code, 0);
  int listed = 0;
  for (const apprentice::tasks::TaskInfo& task : apprentice::tasks::Tasks()) {
    if (!task.commands) continue;
    const size_t heading = help.out.find(task.label + ", --task " + task.id + ":");
    ASSERT_NE(heading, std::string::npos) << task.id << "\n" << help.out;
    for (const auto& c : task.commands()) {
      // under its task's heading, with its one-line help, and runnable
      const size_t at = help.out.find("  " + c.name + " ", heading);
      EXPECT_NE(at, std::string::npos) << c.name;
      EXPECT_NE(help.out.find(c.brief, at), std::string::npos) << c.name;
      const ExecResult own = Exec(c.name + " --help");
      EXPECT_EQ(own.code, 0) << c.name;
      EXPECT_NE(own.out.find("usage: apprentice " + c.name), std::string::npos) << c.name;
      ++listed;
    }
  }
  EXPECT_GE(listed, 7);  // the parking lot's three, the terrain's four
  const ExecResult learn = Exec("learn --help");
  EXPECT_NE(learn.out.find("--task ID"), std::string::npos) << learn.out;
}

}  // namespace
