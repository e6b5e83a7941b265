// End-to-end tests of the `apprentice` batch subcommands through the real executable.

#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

struct RunResult {
  int code = -1;
  std::string out;
  std::string err;
  Json json() const { return Json::parse(out); }
};

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "apprentice-cli-XXXXXX").string();
    dir_ = mkdtemp(tmpl.data());
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  RunResult Run(const std::string& args) const {
    const std::string err_path = Path("stderr.txt");
    const std::string cmd = std::string(APPRENTICE_EXE) + " " + args + " 2>" + err_path + " </dev/null";
    RunResult r;
    FILE* pipe = popen(cmd.c_str(), "r");
    if (!pipe) return r;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, n);
    const int status = pclose(pipe);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream in(err_path);
    std::stringstream ss;
    ss << in.rdbuf();
    r.err = ss.str();
    return r;
  }

  static int Lines(const std::string& text) {
    int lines = 0;
    for (char c : text) lines += c == '\n';
    return lines;
  }

  fs::path dir_;
};

TEST_F(Cli, HelpForEveryCommand) {
  const RunResult main_help = Run("--help");
  EXPECT_EQ(main_help.code, 0);
  for (const char* cmd : {"generate", "demonstrate", "solve", "features", "demo"}) {
    EXPECT_NE(main_help.out.find(cmd), std::string::npos) << cmd;
    const RunResult r = Run(std::string(cmd) + " --help");
    EXPECT_EQ(r.code, 0) << cmd;
    EXPECT_NE(r.out.find("usage: apprentice " + std::string(cmd)), std::string::npos) << r.out;
  }
}

TEST_F(Cli, UsageErrorsExitTwoWithOneLine) {
  for (const char* args : {"frobnicate", "solve", "solve --scenario", "generate gridworld --out x --bogus 1",
                           "demonstrate --scenario s --count many --out d"}) {
    const RunResult r = Run(args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_EQ(Lines(r.err), 1) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }
}

TEST_F(Cli, GenerateDemonstrateFeaturesSolveEndToEnd) {
  const std::string scenario = Path("world.json");
  const RunResult gen = Run("generate gridworld --preset abbeel-ng --size 16 --macro 4 --seed 3 --out " + scenario);
  ASSERT_EQ(gen.code, 0) << gen.err;
  EXPECT_EQ(gen.json()["features"], 16);
  EXPECT_EQ(gen.json()["states"], 256);

  const std::string demos = Path("demos.json");
  const RunResult dem = Run("demonstrate --scenario " + scenario + " --count 400 --seed 5 --out " + demos);
  ASSERT_EQ(dem.code, 0) << dem.err;
  EXPECT_EQ(dem.json()["count"], 400);
  EXPECT_EQ(dem.json()["longest"], 917);  // H for γ = 0.99 and a tail below 0.01

  const RunResult feat = Run("features --scenario " + scenario + " --demos " + demos + " --scale");
  ASSERT_EQ(feat.code, 0) << feat.err;
  const RunResult solve = Run("solve --scenario " + scenario + " --out " + Path("solution.json"));
  ASSERT_EQ(solve.code, 0) << solve.err;
  ASSERT_TRUE(fs::exists(Path("solution.json")));

  // the demonstrations' empirical μ (scaled) estimates the expert's exact μ (scaled): 400 rollouts
  // from uniform starts; each scaled component has a standard error below ~0.015
  const Json mu_hat = feat.json()["mu"];
  const Json mu = solve.json()["feature_expectations_scaled"];
  ASSERT_EQ(mu_hat.size(), 16u);
  double sum_hat = 0, sum = 0;
  for (size_t i = 0; i < 16; ++i) {
    EXPECT_NEAR(mu_hat[i].get<double>(), mu[i].get<double>(), 0.05) << "feature " << i;
    sum_hat += mu_hat[i].get<double>();
    sum += mu[i].get<double>();
  }
  // scaled μ sums to 1 for indicator features (minus the dropped tail, ≤ 0.01 scaled·(1−γ))
  EXPECT_NEAR(sum, 1.0, 1e-9);
  EXPECT_NEAR(sum_hat, 1.0, 1e-3);
}

TEST_F(Cli, SolveReportsTheToyExpertAndItsValue) {
  const std::string scenario = std::string(APPRENTICE_ASSETS_DIR) + "/gridworld/toy-navigation.json";
  const RunResult r = Run("solve --scenario " + scenario);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json j = r.json();
  // path and grass both cost −1, so the expert takes a shortest rock-free route from (0, 3): 3
  // north above the rocks, 9 east; 12 cells at −1, then the goal at +10 (γ = 0.95):
  // V = −Σ_{t<12} 0.95^t + 10·0.95^12
  double v = 0, g = 1;
  for (int t = 0; t < 12; ++t, g *= 0.95) v -= g;
  v += 10 * g;
  EXPECT_NEAR(j["expected_value"].get<double>(), v, 1e-6);
  const Json mu = j["feature_expectations"];
  EXPECT_NEAR(mu[2].get<double>(), 0.0, 1e-12) << "the expert never enters the rocks";
  EXPECT_NEAR(mu[3].get<double>(), g, 1e-9) << "the goal is reached once, after 12 moves";
}

TEST_F(Cli, BadFilesGiveOneLineNamingFileAndPointer) {
  const std::string bad = Path("bad.json");
  std::ofstream(bad) << R"({"format":"apprentice.scenario","version":1,"task":"gridworld","world":{"width":"wide"}})";
  const RunResult r = Run("solve --scenario " + bad);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(bad + ": at /world/width: expected an integer"), std::string::npos) << r.err;

  const RunResult missing = Run("solve --scenario " + Path("nope.json"));
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("cannot open"), std::string::npos);

  // demonstrations that leave the grid
  const std::string scenario = std::string(APPRENTICE_ASSETS_DIR) + "/gridworld/toy-navigation.json";
  const std::string demos = Path("demos.json");
  std::ofstream(demos) << R"({"format":"apprentice.demonstrations","version":1,"task":"gridworld",)"
                          R"("demonstrations":[{"cells":[[0,3],[0,4],[0,5],[0,6],[0,7]]}]})";
  const RunResult off = Run("features --scenario " + scenario + " --demos " + demos);
  EXPECT_EQ(off.code, 1);
  EXPECT_NE(off.err.find("at /demonstrations/0/cells/4: expected a cell on the 10×7 grid"), std::string::npos)
      << off.err;
}

TEST_F(Cli, ScenarioWithoutTrueWeightsNeedsWeights) {
  const std::string scenario = Path("empty.json");
  ASSERT_EQ(Run("generate gridworld --preset empty --size 4 --out " + scenario).code, 0);
  const RunResult r = Run("demonstrate --scenario " + scenario + " --out " + Path("d.json"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no true weights"), std::string::npos) << r.err;
  const std::string weights = Path("w.json");
  std::ofstream(weights) << R"({"format":"apprentice.weights","version":1,"weights":[2.0]})";
  EXPECT_EQ(Run("solve --scenario " + scenario + " --weights " + weights).code, 0);
  std::ofstream(weights) << R"({"format":"apprentice.weights","version":1,"weights":[2.0, 1.0]})";
  const RunResult wrong = Run("solve --scenario " + scenario + " --weights " + weights);
  EXPECT_EQ(wrong.code, 1);
  EXPECT_NE(wrong.err.find("at /weights: expected 1 weights"), std::string::npos) << wrong.err;
}

TEST_F(Cli, DemoWritesItsReport) {
  const RunResult r = Run("demo --out " + Path("demo"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.json()["report"], Path("demo") + "/report.json");
  for (const char* f : {"report.json", "scenario.json", "demonstrations.json", "solution.json"})
    EXPECT_TRUE(fs::exists(dir_ / "demo" / f)) << f;
  EXPECT_NE(r.err.find("report written to"), std::string::npos);
}

TEST_F(Cli, SavesAreAtomicAndNeverClobberOnError) {
  const std::string scenario = Path("keep.json");
  ASSERT_EQ(Run("generate gridworld --preset toy-navigation --out " + scenario).code, 0);
  std::ifstream in(scenario);
  const std::string before((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // an invalid request must leave the existing file as it was
  EXPECT_NE(Run("generate gridworld --preset abbeel-ng --size 8 --macro 16 --out " + scenario).code, 0);
  std::ifstream again(scenario);
  const std::string after((std::istreambuf_iterator<char>(again)), std::istreambuf_iterator<char>());
  EXPECT_EQ(before, after);
}

}  // namespace
