// End-to-end tests of `apprentice imitate` through the real executable, on the gridworld.

#include <gtest/gtest.h>

#include "cli_test_helpers.h"

#include <cmath>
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

class ImitateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("apprentice_imitate_cli_" + std::string(
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  ExecResult Exec(const std::string& args, const std::string& environment = "") {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = "cd '" + dir_.string() + "' && " + environment + "'" + APPRENTICE_EXE + "' " + args + " > '" + out.string() +
                            "' 2> '" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(out), Slurp(err)};
  }
  fs::path dir_;
};

TEST_F(ImitateCli, DaggerOnTheGridworldWritesTheRunTheDataSetAndThePolicy) {
  const ExecResult r = Exec("imitate --task gridworld --algo dagger --iterations 3 episodes=2 --seed 4 --out run.json "
                            "--dataset-out d.json --policy-out p.json --csv effort.csv");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("dagger iteration 3: success"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("dagger done: success rate"), std::string::npos) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["format"], "apprentice.imitation_result");
  EXPECT_EQ(doc["task"], "gridworld");
  EXPECT_EQ(doc["history"].size(), 3u);
  EXPECT_EQ(doc["history"][0]["extras"]["beta"], 1.0);
  EXPECT_EQ(doc["history"][1]["extras"]["beta"], 0.0);
  // no demonstrations given: the expert drove 2 episodes first, then every visited state was
  // labelled; |D| grows by the roll-outs' steps each iteration
  const double d1 = doc["history"][0]["extras"]["dataset_size"], d3 = doc["history"][2]["extras"]["dataset_size"];
  EXPECT_GT(d3, d1);
  EXPECT_EQ(doc["summary"]["dataset_size"], d3);
  EXPECT_EQ(nlohmann::json::parse(Slurp(dir_ / "run.json")), doc);
  const nlohmann::json data = nlohmann::json::parse(Slurp(dir_ / "d.json"));
  EXPECT_EQ(data.dump().find("\"robot\"") != std::string::npos, true) << "learner-visited samples are in D";
  EXPECT_TRUE(fs::exists(dir_ / "p.json"));
  // every sample was placed in the world (a cell centre: x + 0.5, y + 0.5)
  for (const nlohmann::json& s : data["samples"]) {
    const double x = s["position"][0], y = s["position"][1];
    EXPECT_EQ(x - std::floor(x), 0.5) << s.dump();
    EXPECT_EQ(y - std::floor(y), 0.5) << s.dump();
  }
  // success against effort: one point per iteration, the labels |D| and the cumulative
  // interventions of the history, in the JSON and the CSV alike
  ASSERT_EQ(doc["effort"].size(), 3u);
  std::istringstream csv(Slurp(dir_ / "effort.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "algorithm,iteration,labels,expert_queries,interventions,success_rate");
  for (int i = 0; i < 3; ++i) {
    const nlohmann::json& e = doc["effort"][i];
    EXPECT_EQ(e["iteration"], i + 1);
    EXPECT_EQ(e["labels"], doc["history"][i]["extras"]["dataset_size"]);
    EXPECT_EQ(e["expert_queries"], doc["history"][i]["extras"]["expert_queries"]);
    EXPECT_EQ(e["success_rate"], doc["history"][i]["success_rate"]);
    ASSERT_TRUE(std::getline(csv, line));
    std::ostringstream want;
    want.precision(10);
    want << "dagger," << i + 1 << "," << e["labels"].get<double>() << "," << e["expert_queries"].get<double>() << ","
         << e["interventions"].get<double>() << "," << e["success_rate"].get<double>();
    EXPECT_EQ(line, want.str());
  }
  EXPECT_GT(doc["effort"][2]["labels"].get<double>(), doc["effort"][0]["labels"].get<double>());
}

TEST_F(ImitateCli, HgDaggerGetsAScriptedPersonAndBadInputIsAUsageError) {
  const ExecResult hg = Exec("imitate --task gridworld --algo hg-dagger --iterations 1 episodes=2");
  ASSERT_EQ(hg.code, 0) << hg.err;
  EXPECT_NE(hg.err.find("scripted person"), std::string::npos) << hg.err;
  EXPECT_EQ(Exec("imitate --task gridworld --algo nope").code, 2);
  const ExecResult bad = Exec("imitate --task gridworld --algo dagger tau=1");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("dagger has no parameter \"tau\""), std::string::npos) << bad.err;
  const ExecResult terrain = Exec("imitate --task terrain --algo bc");
  EXPECT_EQ(terrain.code, 2);
  EXPECT_NE(terrain.err.find("offers no imitation learner"), std::string::npos) << terrain.err;
}

// libtorch is loaded only when an MLP trains (engine/imitation/torch_trainer.h): a missing module is
// an error that names the path, not a crash at start-up, and a run that trains no MLP never needs it.
TEST_F(ImitateCli, WithoutTheTorchModuleAnMlpFitNamesThePathTriedAndOtherPoliciesStillTrain) {
  const ExecResult mlp =
      Exec("imitate --task gridworld --algo bc --policy mlp", "APPRENTICE_TORCH_MODULE=/nonexistent/libtorch-module.so ");
  EXPECT_EQ(mlp.code, 1) << mlp.err;
  EXPECT_NE(mlp.err.find("could not be loaded"), std::string::npos) << mlp.err;
  EXPECT_NE(mlp.err.find("/nonexistent/libtorch-module.so: no such file"), std::string::npos) << mlp.err;
  const ExecResult knn =
      Exec("imitate --task gridworld --algo bc --policy knn", "APPRENTICE_TORCH_MODULE=/nonexistent/libtorch-module.so ");
  EXPECT_EQ(knn.code, 0) << knn.err;
}

}  // namespace
