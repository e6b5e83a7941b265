// engine/file_io.h: bounded reads, atomic writes that keep the old file, UTF-8 that is always
// valid in messages and output JSON (issue 19: crashes 3, 5 and 7).
#include "engine/file_io.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "engine/json_io.h"

namespace apprentice::engine {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "apprentice-file-io-XXXXXX").string();
    path = mkdtemp(tmpl.data());
  }
  ~TempDir() {
    fs::permissions(path, fs::perms::owner_all, fs::perm_options::add);
    fs::remove_all(path);
  }
};

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int EntriesIn(const fs::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

// a disk that fills after `bytes`: writes past it fail with EFBIG (SIGXFSZ ignored), even as root
struct FileSizeLimit {
  rlimit old{};
  explicit FileSizeLimit(rlim_t bytes) {
    signal(SIGXFSZ, SIG_IGN);
    getrlimit(RLIMIT_FSIZE, &old);
    rlimit r = old;
    r.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &r);
  }
  ~FileSizeLimit() { setrlimit(RLIMIT_FSIZE, &old); }
};

TEST(ReadFileBounded, ReadsAFileWhole) {
  TempDir dir;
  const fs::path p = dir.path / "a.txt";
  std::ofstream(p) << "hello\nworld";
  Result<std::string> r = ReadFileBounded(p.string());
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(*r, "hello\nworld");
}

TEST(ReadFileBounded, ADirectoryIsADirectoryNotAnEmptyFile) {
  TempDir dir;
  Result<std::string> r = ReadFileBounded(dir.path.string());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(dir.path.string() + ": is a directory"), std::string::npos) << r.error().message;
}

TEST(ReadFileBounded, DevZeroStopsAtTheLimitWithAMessage) {
  Result<std::string> r = ReadFileBounded("/dev/zero", 1 << 20);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("/dev/zero: not a regular file, and longer than the limit of 1 MiB"),
            std::string::npos)
      << r.error().message;
}

TEST(ReadFileBounded, AFileOverTheLimitIsRefusedBeforeItIsRead) {
  TempDir dir;
  const fs::path p = dir.path / "big.json";
  std::ofstream(p) << std::string(5000, ' ');
  Result<std::string> r = ReadFileBounded(p.string(), 4096);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("the file is 4.9 KiB, larger than the limit of 4.0 KiB"), std::string::npos)
      << r.error().message;
  EXPECT_TRUE(ReadFileBounded(p.string(), 5000).ok());
}

TEST(ReadFileBounded, MissingFileNamesTheReason) {
  Result<std::string> r = ReadFileBounded("/nonexistent/x.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "/nonexistent/x.json: cannot open (No such file or directory)");
}

TEST(LoadJsonDocument, RefusesDirectoriesAndDevices) {
  TempDir dir;
  Status st = LoadJsonDocument(dir.path.string(), [](const JsonCursor&) {});
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("is a directory"), std::string::npos) << st.error().message;
  st = LoadJsonDocument("/dev/zero", [](const JsonCursor&) {});
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("/dev/zero: not a regular file"), std::string::npos) << st.error().message;
}

TEST(WriteFileAtomic, AFullDiskKeepsTheOldFileAndLeavesNoTemporary) {
  TempDir dir;
  const fs::path p = dir.path / "keep.png";
  ASSERT_TRUE(WriteFileAtomic(p.string(), "old contents").ok());
  Status st = Status::Ok();
  {
    FileSizeLimit full(16 << 10);
    st = WriteFileAtomic(p.string(), std::string(64 << 10, 'x'));
  }
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("write failed (File too large); the old file, if any, is unchanged"),
            std::string::npos)
      << st.error().message;
  EXPECT_EQ(Slurp(p), "old contents");
  EXPECT_EQ(EntriesIn(dir.path), 1) << "no temporary file may be left behind";
}

TEST(WriteFileAtomic, MissingFolderAndReadOnlyFolderKeepTheOldFile) {
  TempDir dir;
  Status st = WriteFileAtomic((dir.path / "missing" / "f.csv").string(), "x");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("cannot create a temporary file in"), std::string::npos) << st.error().message;
  EXPECT_NE(st.error().message.find("No such file or directory"), std::string::npos) << st.error().message;
  const fs::path p = dir.path / "old.csv";
  ASSERT_TRUE(WriteFileAtomic(p.string(), "a,b\n").ok());
  EXPECT_EQ((fs::status(p).permissions() & fs::perms::all), fs::perms(0644));
  if (geteuid() != 0) {  // root writes into read-only folders
    fs::permissions(dir.path, fs::perms(0555));
    st = WriteFileAtomic(p.string(), "new");
    fs::permissions(dir.path, fs::perms(0755));
    ASSERT_FALSE(st.ok());
    EXPECT_NE(st.error().message.find("Permission denied"), std::string::npos) << st.error().message;
  }
  st = WriteFileAtomic(dir.path.string(), "x");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("is a directory"), std::string::npos) << st.error().message;
  EXPECT_EQ(Slurp(p), "a,b\n");
  EXPECT_EQ(EntriesIn(dir.path), 1);
}

TEST(WriteFileAtomic, TwoWritersNeverShareATemporaryFile) {
  TempDir dir;
  const fs::path p = dir.path / "same.json";
  // the temporary name is unique (mkstemp): a stale fixed-name ".tmp" is not touched
  std::ofstream(dir.path / "same.json.tmp") << "someone else's";
  ASSERT_TRUE(WriteFileAtomic(p.string(), "mine").ok());
  EXPECT_EQ(Slurp(dir.path / "same.json.tmp"), "someone else's");
  EXPECT_EQ(Slurp(p), "mine");
}

TEST(SanitizeUtf8, ReplacesInvalidBytesAndKeepsValidText) {
  EXPECT_EQ(SanitizeUtf8("plain ascii"), "plain ascii");
  EXPECT_EQ(SanitizeUtf8("μ_E ≈ 0, 😀"), "μ_E ≈ 0, 😀");
  EXPECT_EQ(SanitizeUtf8("a\xff" "b"), "a\xEF\xBF\xBD" "b");
  EXPECT_EQ(SanitizeUtf8("\xC3"), "\xEF\xBF\xBD");                   // truncated sequence
  EXPECT_EQ(SanitizeUtf8("\xED\xA0\x80"), "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD");  // a surrogate
  EXPECT_EQ(SanitizeUtf8("\xC0\xAF"), "\xEF\xBF\xBD\xEF\xBF\xBD");   // overlong '/'
  EXPECT_EQ(SanitizeUtf8("bell\a"), "bell\xEF\xBF\xBD");             // control characters too
  EXPECT_EQ(SanitizeUtf8("tab\tok"), "tab\tok");
}

TEST(DumpJson, InvalidUtf8NeverThrows) {
  const Json doc{{"path", "/tmp/bad\xff\xfe.json"}, {"error", std::string("word \xC3")}};
  EXPECT_THROW((void)doc.dump(), Json::type_error) << "nlohmann's default throws: the reason for DumpJson";
  std::string text;
  ASSERT_NO_THROW(text = DumpJson(doc));
  EXPECT_EQ(text, "{\"path\":\"/tmp/bad\xEF\xBF\xBD\xEF\xBF\xBD.json\",\"error\":\"word \xEF\xBF\xBD\"}");
  ASSERT_NO_THROW(text = FormatJson(doc));
  EXPECT_EQ(text, DumpJson(doc) + "\n");  // a short object stays on one line
  TempDir dir;
  EXPECT_TRUE(SaveJson((dir.path / "r.json").string(), doc).ok());
}

TEST(LoadJson, MessagesQuotingBadBytesAreValidUtf8) {
  // a string member with invalid UTF-8 where a number is expected, and a file name with bad bytes
  const std::string text = "{\"format\": \"test.doc\", \"version\": \"v\xff\"}";
  Status st = LoadJsonText(text, "doc\xfe.json", [](const JsonCursor& root) { CheckHeader(root, "test.doc", 1); });
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(SanitizeUtf8(st.error().message), st.error().message) << st.error().message;
  EXPECT_NE(st.error().message.find("doc\xEF\xBF\xBD.json"), std::string::npos) << st.error().message;
  // nlohmann's parse error quotes the bytes it read
  st = LoadJsonText("[\"\xff\"]", "x.json", [](const JsonCursor&) {});
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(SanitizeUtf8(st.error().message), st.error().message) << st.error().message;
  EXPECT_NO_THROW((void)DumpJson(Json{{"error", st.error().message}}));
}

TEST(JsonCursor, ArraySizeAtMostNamesThePlaceAndTheLimit) {
  Status st = LoadJsonText("{\"items\": [1, 2, 3]}", "doc.json",
                           [](const JsonCursor& root) { (void)root["items"].ArraySizeAtMost(2, "items"); });
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message, "doc.json: at /items: 3 items, more than the limit of 2 (docs/file-formats.md, Limits)");
}

}  // namespace
}  // namespace apprentice::engine
