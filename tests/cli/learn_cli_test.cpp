// End-to-end tests of `apprentice learn` and `apprentice evaluate` through the real executable.

#include <gtest/gtest.h>

#include "cli_test_helpers.h"

#include <algorithm>
#include <cstdio>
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
using apprentice::cli_test::CountLines;

class LearnCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("apprentice_learn_cli_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  ExecResult Exec(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = std::string("cd '") + dir_.string() + "' && '" + APPRENTICE_EXE + "' " + args +
                            " > '" + out.string() + "' 2> '" + err.string() + "'";
    ExecResult r;
    const int status = std::system(cmd.c_str());
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = Slurp(out);
    r.err = Slurp(err);
    return r;
  }

  // a 16 × 16 Abbeel & Ng world (4 × 4 macro-cells) and 10 expert demonstrations
  void MakeWorld(const std::string& name = "s.json", int seed = 1) {
    ASSERT_EQ(Exec("generate gridworld --preset abbeel-ng --size 16 --macro 4 --seed " +
                   std::to_string(seed) + " --out " + name).code, 0);
    ASSERT_EQ(Exec("demonstrate --scenario " + name + " --count 10 --seed 2 --out d.json").code, 0);
  }

  fs::path dir_;
};

// --expert exact: μ_E is the expert's own (no sampling error), close to the mean of many sampled
// demonstrations' μ̂_E and closer than 10 demonstrations' (independent: the sampled estimate)
TEST_F(LearnCli, ExactExpertFeaturesNeedNoDemonstrations) {
  MakeWorld();
  ASSERT_EQ(Exec("demonstrate --scenario s.json --count 400 --seed 5 --out many.json").code, 0);
  const ExecResult exact = Exec("learn --scenario s.json --expert exact --algo projection --iterations 3 --out e.json");
  ASSERT_EQ(exact.code, 0) << exact.err;
  const ExecResult sampled = Exec("learn --scenario s.json --demos many.json --algo projection --iterations 1 --out m.json");
  ASSERT_EQ(sampled.code, 0) << sampled.err;
  const auto e = nlohmann::json::parse(Slurp(dir_ / "e.json"));
  const auto m = nlohmann::json::parse(Slurp(dir_ / "m.json"));
  EXPECT_EQ(e["demonstrations"]["expert"], "exact");
  ASSERT_EQ(e["mu_expert"].size(), m["mu_expert"].size());
  double worst = 0.0;
  for (size_t i = 0; i < e["mu_expert"].size(); ++i)
    worst = std::max(worst, std::abs(double(e["mu_expert"][i]) - double(m["mu_expert"][i])));
  EXPECT_LT(worst, 0.01);  // 400 demonstrations: sampling error well below this
  // learners that need state sequences say so; a bad value names the option
  EXPECT_NE(Exec("learn --scenario s.json --expert exact --algo maxent --out x.json").err.find("--demos"), std::string::npos);
  EXPECT_NE(Exec("learn --scenario s.json --expert maybe --algo projection --out x.json").err.find("--expert must be"),
            std::string::npos);
}

TEST_F(LearnCli, ProjectionRunWritesAResultThatEvaluates) {
  MakeWorld();
  const ExecResult learn =
      Exec("learn --scenario s.json --demos d.json --algo projection --iterations 6 --out r.json --csv r.csv");
  ASSERT_EQ(learn.code, 0) << learn.err;
  EXPECT_EQ(CountLines(learn.err, "projection iteration"), 7);  // iteration 0 (π(0)) + 6
  const auto summary = nlohmann::json::parse(learn.out);
  EXPECT_EQ(summary["written"], "r.json");
  EXPECT_EQ(summary["algorithm"], "projection");
  const auto result = nlohmann::json::parse(Slurp(dir_ / "r.json"));
  EXPECT_EQ(result["format"], "apprentice.learning_result");
  EXPECT_EQ(result["version"], 1);
  EXPECT_EQ(result["iterations"].size(), 7u);
  EXPECT_EQ(result["final"]["policies"].size(), 7u);
  EXPECT_EQ(result["mu_expert"].size(), 16u);
  double lambda_sum = 0.0;
  for (double l : result["final"]["lambda"]) {
    EXPECT_GE(l, 0.0);
    lambda_sum += l;
  }
  EXPECT_NEAR(lambda_sum, 1.0, 1e-9);
  // the CSV: a header and one row per iteration, the margin column equal to the JSON's
  const std::string csv = Slurp(dir_ / "r.csv");
  EXPECT_EQ(csv.rfind("iteration,objective_name,objective,mu_distance,seconds,converged,", 0), 0u) << csv.substr(0, 200);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 8);
  EXPECT_NE(csv.find("\n6,margin,"), std::string::npos);

  const ExecResult eval = Exec("evaluate --scenario s.json --result r.json");
  ASSERT_EQ(eval.code, 0) << eval.err;
  const auto report = nlohmann::json::parse(eval.out);
  const double ratio = report["value_ratio"];
  EXPECT_GT(ratio, 0.8);
  EXPECT_LT(ratio, 1.0 + 1e-9);  // the expert is optimal for the true weights
  // the learner's own mixture distance and the evaluation's exact recomputation agree
  EXPECT_NEAR(double(report["distance_to_demonstrations"]), double(summary["mix_distance"]), 1e-9);
  EXPECT_GE(double(report["closest_single_distance_to_demonstrations"]),
            double(report["distance_to_demonstrations"]) - 1e-12);
  // the learned-behaviour metrics: ‖·‖∞ between ‖·‖₂/√k and ‖·‖₂ (k = 16), the value difference
  // is the value gap, the agreement a fraction
  const double l2 = report["distance_to_demonstrations"], linf = report["mu_distance_linf"];
  EXPECT_LE(linf, l2 + 1e-12);
  EXPECT_GE(linf, l2 / 4.0 - 1e-12);
  EXPECT_NEAR(double(report["value_difference"]),
              double(report["true_value_expert"]) - double(report["true_value_learned"]), 1e-12);
  EXPECT_GE(double(report["value_difference"]), -1e-9);
  EXPECT_GE(double(report["policy_agreement"]), 0.0);
  EXPECT_LE(double(report["policy_agreement"]), 1.0);
}

TEST_F(LearnCli, SameSeedSameResult) {
  MakeWorld();
  ASSERT_EQ(Exec("learn --scenario s.json --demos d.json --algo max-margin --iterations 4 --seed 7 --out a.json").code, 0);
  const auto a = nlohmann::json::parse(Exec("learn --scenario s.json --demos d.json --algo max-margin "
                                            "--iterations 4 --seed 7 --out b.json").out);
  const auto ra = nlohmann::json::parse(Slurp(dir_ / "a.json"));
  const auto rb = nlohmann::json::parse(Slurp(dir_ / "b.json"));
  EXPECT_EQ(ra["final"]["weights"], rb["final"]["weights"]);
  EXPECT_EQ(ra["final"]["lambda"], rb["final"]["lambda"]);
  EXPECT_EQ(a["algorithm"], "max-margin");
}

TEST_F(LearnCli, BadInputGivesOneClearMessage) {
  MakeWorld();
  const std::string base = "learn --scenario s.json --demos d.json --out r.json ";
  ExecResult r = Exec(base + "--algo projection --epsilon 0");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--epsilon must be > 0"), std::string::npos) << r.err;
  r = Exec(base + "--algo projection --iterations 0");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--iterations must be at least 1"), std::string::npos) << r.err;
  r = Exec(base + "--algo nope");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown --algo"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "r.json"));

  // demonstrations recorded in another scenario of the same size
  ASSERT_EQ(Exec("generate gridworld --preset abbeel-ng --size 16 --macro 8 --seed 9 --out other.json").code, 0);
  r = Exec("learn --scenario other.json --demos d.json --algo projection --out r.json");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("another scenario"), std::string::npos) << r.err;

  // no demonstrations at all
  auto demos = nlohmann::json::parse(Slurp(dir_ / "d.json"));
  demos["demonstrations"] = nlohmann::json::array();
  std::ofstream(dir_ / "empty.json") << demos.dump();
  r = Exec("learn --scenario s.json --demos empty.json --algo projection --out r.json");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("no demonstrations"), std::string::npos) << r.err;
}

TEST_F(LearnCli, CorruptResultNamesFileAndPointer) {
  MakeWorld();
  ASSERT_EQ(Exec("learn --scenario s.json --demos d.json --algo projection --iterations 2 --out r.json").code, 0);
  auto result = nlohmann::json::parse(Slurp(dir_ / "r.json"));
  result["final"]["lambda"][1] = "x";
  std::ofstream(dir_ / "bad.json") << result.dump();
  ExecResult r = Exec("evaluate --scenario s.json --result bad.json");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("bad.json: at /final/lambda/1: expected a number"), std::string::npos) << r.err;
  result = nlohmann::json::parse(Slurp(dir_ / "r.json"));
  result["version"] = 99;
  std::ofstream(dir_ / "future.json") << result.dump();
  r = Exec("evaluate --scenario s.json --result future.json");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("future.json"), std::string::npos) << r.err;
  // a result from another scenario
  ASSERT_EQ(Exec("generate gridworld --preset abbeel-ng --size 16 --macro 8 --seed 9 --out other.json").code, 0);
  r = Exec("evaluate --scenario other.json --result r.json");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("another scenario"), std::string::npos) << r.err;
}

}  // namespace

namespace {

// --require-terminal reaches MaxEnt's require_terminal (through the learner registry): on the toy
// world, whose goal is terminal, it changes the run and is recorded in the result's options
TEST_F(LearnCli, RequireTerminalSetsMaxEntsGoalConditionedForm) {
  ASSERT_EQ(Exec("generate gridworld --preset toy-navigation --out toy.json").code, 0);
  ASSERT_EQ(Exec("demonstrate --scenario toy.json --count 3 --seed 2 --out d.json").code, 0);
  const ExecResult free_paths = Exec("learn --scenario toy.json --demos d.json --algo maxent --iterations 3 --out a.json");
  ASSERT_EQ(free_paths.code, 0) << free_paths.err;
  const ExecResult goal_paths =
      Exec("learn --scenario toy.json --demos d.json --algo maxent --iterations 3 --require-terminal --out b.json");
  ASSERT_EQ(goal_paths.code, 0) << goal_paths.err;
  const auto a = nlohmann::json::parse(Slurp(dir_ / "a.json"));
  const auto b = nlohmann::json::parse(Slurp(dir_ / "b.json"));
  EXPECT_FALSE(a["options"].contains("require_terminal"));
  EXPECT_EQ(b["options"]["require_terminal"], true);
  EXPECT_NE(a["iterations"][0]["mu"], b["iterations"][0]["mu"]);  // only goal-reaching paths count
  const ExecResult wrong = Exec("learn --scenario toy.json --demos d.json --algo projection --require-terminal --out c.json");
  EXPECT_NE(wrong.code, 0);
  EXPECT_NE(wrong.err.find("--require-terminal applies to --algo maxent only"), std::string::npos) << wrong.err;
}

// The column `column` of a CSV with a header row, as numbers
std::vector<double> CsvColumn(const std::string& csv, const std::string& column) {
  std::istringstream is(csv);
  std::string line;
  std::getline(is, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string f; std::getline(hs, f, ',');) header.push_back(f);
  const size_t at = std::find(header.begin(), header.end(), column) - header.begin();
  std::vector<double> out;
  while (std::getline(is, line)) {
    std::stringstream ls(line);
    std::string f;
    for (size_t i = 0; i <= at && std::getline(ls, f, ','); ++i) {}
    out.push_back(std::stod(f));
  }
  return out;
}

// MaxEnt (2008) in the run's units (issue #17: its CSV's mu_distance rose 115 → 822 while it
// converged, undiscounted path counts against a discounted, (1−γ)-scaled μ_E): on a 16² Abbeel & Ng
// world the distance is in scaled units (‖·‖₂ of two points of [0, 1]^16 whose components sum to
// at most 1 is at most √2), falls as the gradient falls, and the summary's mix_distance is the last
// record's distance
TEST_F(LearnCli, MaxEntCsvDistanceFallsInTheUnitsOfMuE) {
  MakeWorld();
  const ExecResult learn = Exec("learn --scenario s.json --demos d.json --algo maxent --iterations 15 --rate 0.5 "
                                "--out r.json --csv r.csv");
  ASSERT_EQ(learn.code, 0) << learn.err;
  const std::string csv = Slurp(dir_ / "r.csv");
  const std::vector<double> distance = CsvColumn(csv, "mu_distance"), grad = CsvColumn(csv, "objective");
  ASSERT_EQ(distance.size(), 15u);
  for (double d : distance) EXPECT_LE(d, std::sqrt(2.0)) << csv;
  EXPECT_LT(grad.back(), 0.5 * grad.front());
  EXPECT_LT(distance.back(), 0.5 * distance.front()) << csv;
  const auto summary = nlohmann::json::parse(learn.out);
  EXPECT_NEAR(double(summary["mix_distance"]), distance.back(), 1e-6);
}

// MWAL assumes features where more is better: the toy world's terrains include costs (rocks),
// so `learn --algo mwal` refuses there and says why, and runs on an Abbeel & Ng world (w* >= 0)
TEST_F(LearnCli, MwalOnlyWhereMoreIsBetter) {
  ASSERT_EQ(Exec("generate gridworld --preset toy-navigation --out toy.json").code, 0);
  ASSERT_EQ(Exec("demonstrate --scenario toy.json --count 3 --seed 2 --out d.json").code, 0);
  const ExecResult toy = Exec("learn --scenario toy.json --demos d.json --algo mwal --iterations 3 --out a.json");
  EXPECT_NE(toy.code, 0);
  EXPECT_NE(toy.err.find("more is better"), std::string::npos) << toy.err;
  MakeWorld();
  const ExecResult an = Exec("learn --scenario s.json --demos d.json --algo mwal --iterations 3 --out b.json");
  EXPECT_EQ(an.code, 0) << an.err;
}

TEST_F(LearnCli, EveryAlgorithmLearnsAndEvaluates) {
  MakeWorld();
  for (const std::string algo : {"max-margin", "projection", "mwal", "mmp", "maxent", "maxcausalent"}) {
    SCOPED_TRACE(algo);
    const ExecResult learn = Exec("learn --scenario s.json --demos d.json --algo " + algo +
                                  " --iterations 3 --out r_" + algo + ".json");
    ASSERT_EQ(learn.code, 0) << learn.err;
    EXPECT_GE(CountLines(learn.err, algo + " iteration"), 3);
    const auto summary = nlohmann::json::parse(learn.out);
    EXPECT_EQ(summary["algorithm"], algo);
    for (double w : summary["weights"]) EXPECT_TRUE(std::isfinite(w));
    const ExecResult eval = Exec("evaluate --scenario s.json --result r_" + algo + ".json");
    ASSERT_EQ(eval.code, 0) << eval.err;
    const auto report = nlohmann::json::parse(eval.out);
    EXPECT_LE(double(report["value_ratio"]), 1.0 + 1e-9);
    EXPECT_GE(double(report["distance_to_expert"]), 0.0);
  }
}

}  // namespace

namespace {

// The reduced Abbeel & Ng reproduction (32 × 32, 4 × 4 macro-cells, 2 worlds): Fig. 3's curves fall
// and Fig. 4's IRL beats the baselines with few demonstrations.
TEST_F(LearnCli, ReducedAbbeelNgReproduction) {
  const ExecResult r = Exec("reproduce abbeel-ng --size 32 --macro 4 --runs 2 --iterations 12 "
                            "--trajectories 1,100 --fig4-runs 2 --out rep");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(Slurp(dir_ / "rep" / "summary.json"));
  // the paper's projection (no clamp of c), an exact expert, standard errors over the 2 worlds
  EXPECT_EQ(summary["projection_clamp"], false);
  EXPECT_NE(std::string(summary["expert"]).find("policy iteration"), std::string::npos);
  const auto& fig3 = summary["fig3"];
  ASSERT_EQ(fig3.size(), 13u);
  for (size_t i = 2; i < fig3.size(); ++i)
    for (const char* key : {"max_margin_t", "projection_t", "max_margin_mix", "projection_mix"})
      EXPECT_LE(double(fig3[i][key]), double(fig3[i - 1][key]) + 1e-12) << key << " at " << i;
  EXPECT_LT(double(fig3[12]["max_margin_t"]), 0.05 * double(fig3[1]["max_margin_t"]));
  EXPECT_LT(double(fig3[12]["projection_mix"]), 0.05 * double(fig3[0]["projection_mix"]));
  const auto& fig4 = summary["fig4"];
  ASSERT_EQ(fig4.size(), 2u);
  for (const char* irl : {"irl_projection", "irl_nonzero"})
    for (const char* baseline : {"mimic", "macro_majority", "macro_stochastic"})
      EXPECT_GT(double(fig4[0][irl]), double(fig4[0][baseline]) + 0.2) << irl << " vs " << baseline;
  for (const char* irl : {"irl_projection", "irl_nonzero"}) {
    EXPECT_GT(double(fig4[1][irl]), 0.9) << irl;
    EXPECT_LE(double(fig4[1][irl]), 1.0 + 1e-9) << irl;
    // a standard error of two worlds' ratios: |a − b|/2 > 0, below the spread of a ratio in [0, 1]
    EXPECT_GT(double(fig4[0][std::string(irl) + "_se"]), 0.0) << irl;
    EXPECT_LT(double(fig4[0][std::string(irl) + "_se"]), 0.5) << irl;
  }
  EXPECT_GT(double(fig3[3]["projection_t_se"]), 0.0);
  EXPECT_TRUE(fs::exists(dir_ / "rep" / "fig3_distance.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "rep" / "fig4_value_ratio.csv"));
  for (const char* png : {"fig3.png", "fig4.png"}) {
    const std::string bytes = Slurp(dir_ / "rep" / png);
    ASSERT_GT(bytes.size(), 1000u) << png;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
  }
}

}  // namespace
