// Issue 19 in the workbench, headless (EGL): huge finite weights draw, a script word that is not
// UTF-8 still gives a report, a script that is /dev/zero or a folder is a message, a screenshot on
// a full disk keeps the old PNG.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>

#include "run_script.h"

namespace apprentice::gui::testing {
namespace {

namespace fs = std::filesystem;

const std::string kExe = APPRENTICE_EXE;

// nlohmann's strict dump throws on invalid UTF-8
bool ValidUtf8(const std::string& s) {
  try {
    (void)nlohmann::json(s).dump();
    return true;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

TEST(Robustness, HugeWeightsDrawWithoutACrash) {
  const RunResult r = RunScript("huge-weights.txt", "huge-weights");
  ASSERT_EQ(r.rc, 0) << r.stderr_text;
  for (const char* shot : {"huge-true", "huge-what-if", "huge-negative", "huge-learned"})
    EXPECT_TRUE(fs::exists(r.out + "/" + shot + ".png")) << shot;
  ASSERT_TRUE(r.report.is_object());
  EXPECT_TRUE(r.report["ok"].get<bool>());
}

TEST(Robustness, ScriptWordsThatAreNotUtf8StillWriteTheReport) {
  const RunResult r = RunScript("bad-utf8.txt", "bad-utf8");
  EXPECT_EQ(r.rc, 1) << r.stderr_text;
  ASSERT_TRUE(r.report.is_object()) << "report.json must be written (and be valid JSON)";
  EXPECT_FALSE(r.report["ok"].get<bool>());
  const std::string message = r.report["error"]["message"].get<std::string>();
  EXPECT_NE(message.find("no-such-\xEF\xBF\xBD\xEF\xBF\xBD.json"), std::string::npos) << message;
  EXPECT_NE(r.stderr_text.find("bad-utf8.txt:2: "), std::string::npos) << r.stderr_text;
  EXPECT_EQ(r.stderr_text.find('\xff'), std::string::npos) << "stderr quotes the word sanitised";
  EXPECT_TRUE(ValidUtf8(message));
}

TEST(Robustness, AScriptThatIsDevZeroOrAFolderIsAMessage) {
  const RunResult zero = RunScript("/dev/zero", "dev-zero");
  EXPECT_EQ(zero.rc, 1);
  EXPECT_NE(zero.stderr_text.find("/dev/zero: not a regular file, and longer than the limit of 1 MiB"), std::string::npos)
      << zero.stderr_text;
  const RunResult folder = RunScript(std::string(APPRENTICE_TEST_SCRIPTS), "folder");
  EXPECT_EQ(folder.rc, 1);
  EXPECT_NE(folder.stderr_text.find("is a directory"), std::string::npos) << folder.stderr_text;
}

TEST(Robustness, ScreenshotOnAFullDiskKeepsTheOldPng) {
  const std::string out = std::string(APPRENTICE_TEST_OUT) + "/full-disk";
  fs::remove_all(out);
  fs::create_directories(out);
  std::ofstream(out + "/shot.png") << "the old screenshot";
  // at most 64 KiB a file (dash counts 512-byte blocks): report.json fits, a 1280 × 800 PNG does not
  // stderr through a pipe (not under the limit), the status into rc.txt
  const std::string cmd = "cd '" + out + "' && { sh -c \"trap '' XFSZ; ulimit -f 128; exec '" + kExe +
                          "' --headless --script '" + APPRENTICE_TEST_SCRIPTS + "/full-disk.txt' --out '" + out +
                          "' --size 1280x800\"; echo $? >'" + out + "/../full-disk-rc.txt'; } 2>&1 | cat >'" + out +
                          "/../full-disk-stderr.txt'";
  (void)std::system(cmd.c_str());
  const std::string err = Slurp(out + "/../full-disk-stderr.txt");
  EXPECT_EQ(Slurp(out + "/../full-disk-rc.txt"), "1\n") << err;
  EXPECT_NE(err.find("shot.png: write failed (File too large); the old file, if any, is unchanged"), std::string::npos) << err;
  EXPECT_EQ(Slurp(out + "/shot.png"), "the old screenshot");
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_NE(e.path().filename().string()[0], '.') << "temporary file left: " << e.path();
  const nlohmann::json report = nlohmann::json::parse(Slurp(out + "/report.json"), nullptr, false);
  ASSERT_TRUE(report.is_object());
  EXPECT_FALSE(report["ok"].get<bool>()) << "the failed screenshot is reported, not ok";
}

}  // namespace
}  // namespace apprentice::gui::testing
