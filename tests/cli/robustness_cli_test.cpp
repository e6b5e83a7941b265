// Issue 19 through the real executable: loaders given /dev/zero, a directory or bad UTF-8; writers
// on a full disk (a file-size limit: `ulimit -f`, with SIGXFSZ ignored, fails writes as a full disk
// does, even as root) keep the old file and leave no temporary file; `apprentice FILE.json`.
#include <gtest/gtest.h>

#include "cli_test_helpers.h"
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int code = -1;
  std::string out, err;
};

class Robustness : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "apprentice-robust-XXXXXX").string();
    dir_ = mkdtemp(tmpl.data());
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  // `limit_kib` > 0: the run's files may not grow past it (a full disk)
  Outcome Apprentice(const std::string& args, int limit_kib = 0, const std::string& env = "") const {
    std::string inner = std::string(limit_kib > 0 ? "trap '' XFSZ; ulimit -f " + std::to_string(limit_kib * 2) + "; " : "") +
                        "exec " + env + " '" + APPRENTICE_EXE + "' " + args;
    // stderr through a pipe (not a file, so not under the size limit); the status into rc.txt
    const std::string cmd = std::string("{ sh -c \"") + inner + "\" </dev/null; echo $? >" + Path("rc.txt") + "; } 2>&1 >" +
                            Path("stdout.txt") + " | cat >" + Path("stderr.txt");
    Outcome r;
    (void)std::system(cmd.c_str());
    r.code = std::stoi("0" + Slurp(Path("rc.txt")));
    r.out = Slurp(Path("stdout.txt"));
    r.err = Slurp(Path("stderr.txt"));
    return r;
  }
  static std::string Slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  // files whose name starts with '.': WriteFileAtomic's temporary files
  static int HiddenFilesIn(const fs::path& dir) {
    int n = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir)) n += e.path().filename().string().rfind('.', 0) == 0;
    return n;
  }
  fs::path dir_;
};

using apprentice::cli_test::kAssets;

TEST_F(Robustness, LoadersRefuseDevZeroAndDirectoriesWithAMessage) {
  Outcome r = Apprentice("solve --scenario /dev/zero");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("/dev/zero: not a regular file, and longer than the limit of 64 MiB"), std::string::npos) << r.err;
  r = Apprentice("solve --scenario " + dir_.string());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find(dir_.string() + ": is a directory"), std::string::npos) << r.err;
  r = Apprentice("terrain-convert --in /dev/zero --out " + Path("x.json"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("/dev/zero: not a"), std::string::npos) << r.err;
  r = Apprentice("terrain-convert --in " + dir_.string() + "/ --out " + Path("x.json"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
}

TEST_F(Robustness, InvalidUtf8InAPathGivesAValidUtf8Message) {
  const Outcome r = Apprentice(std::string("solve --scenario '") + Path("bad\xff\xfe.json") + "'");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("bad\xEF\xBF\xBD\xEF\xBF\xBD.json: cannot open"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("\xff"), std::string::npos);
}

TEST_F(Robustness, TerrainPngExportOnAFullDiskKeepsTheOldFile) {
  std::ofstream(Path("old.png")) << "the old export";
  const Outcome r = Apprentice("terrain-convert --in " + kAssets + "/terrain/training.json --out " + Path("old.png"), 8);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("old.png: write failed (File too large); the old file, if any, is unchanged"), std::string::npos)
      << r.err;
  EXPECT_EQ(Slurp(Path("old.png")), "the old export");
  EXPECT_EQ(HiddenFilesIn(dir_), 0) << "no temporary file left";
  EXPECT_FALSE(fs::exists(Path("old.png.tmp")));
  // and with room, the export replaces it
  const Outcome ok = Apprentice("terrain-convert --in " + kAssets + "/terrain/training.json --out " + Path("old.png"));
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(Slurp(Path("old.png")).substr(1, 3), "PNG");
}

TEST_F(Robustness, ReproduceOnAFullDiskKeepsTheOldCsvs) {
  const fs::path out = dir_ / "repro";
  fs::create_directories(out);
  std::ofstream(out / "fig3_distance.csv") << "old,csv\n";
  const std::string args = "reproduce abbeel-ng --size 8 --macro 2 --runs 1 --iterations 2 --trajectories 1 "
                           "--fig4-runs 1 --out " + out.string();
  const Outcome r = Apprentice(args, 4);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(out / "fig3_distance.csv"), "old,csv\n");
  EXPECT_EQ(HiddenFilesIn(dir_), 0);
  const Outcome ok = Apprentice(args);
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(Slurp(out / "fig3_distance.csv").rfind("method,run,iteration", 0), 0u);
}

TEST_F(Robustness, DemoOutOnAFullDiskKeepsTheOldReport) {
  const fs::path out = dir_ / "demo";
  fs::create_directories(out);
  std::ofstream(out / "report.json") << "{\"old\": true}";
  const Outcome r = Apprentice("demo --out " + out.string(), 2);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(out / "report.json"), "{\"old\": true}");
  EXPECT_EQ(HiddenFilesIn(dir_), 0);
}

// docs/workbench.md: `apprentice SCENARIO.json` opens the workbench on it (was "unknown command")
TEST_F(Robustness, ABareScenarioArgumentOpensTheWorkbench) {
  if (Apprentice("--has-gui").code != 0) GTEST_SKIP() << "built without the workbench";
  const Outcome r = Apprentice(kAssets + "/gridworld/toy-navigation.json", 0, "env -u DISPLAY -u WAYLAND_DISPLAY");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("no display"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("unknown command"), std::string::npos) << r.err;
  // a name that is neither a command nor a file is still an unknown command
  const Outcome typo = Apprentice("solv");
  EXPECT_EQ(typo.code, 2);
  EXPECT_NE(typo.err.find("unknown command \"solv\""), std::string::npos) << typo.err;
}

}  // namespace
