#include "engine/json_io.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

namespace apprentice::engine {
namespace {

namespace fs = std::filesystem;

struct JsonTempDir {
  fs::path path;
  JsonTempDir() {
    std::string tmpl = (fs::temp_directory_path() / "apprentice-json-XXXXXX").string();
    path = mkdtemp(tmpl.data());
  }
  ~JsonTempDir() { fs::remove_all(path); }
};

// a tiny document type: {"format": "test.doc", "version": 1, "items": [{"n": int 0..9}]}
Status LoadItems(const std::string& text, std::vector<int>* out) {
  std::vector<int> items;
  Status st = LoadJsonText(text, "doc.json", [&](const JsonCursor& root) {
    CheckHeader(root, "test.doc", 1);
    const JsonCursor list = root["items"];
    for (size_t i = 0; i < list.ArraySize(); ++i) items.push_back(static_cast<int>(list.At(i)["n"].Int(0, 9)));
  });
  if (st) *out = items;  // never a partial load
  return st;
}

std::string MessageOf(const std::string& text) {
  std::vector<int> items{-1};
  Status st = LoadItems(text, &items);
  EXPECT_FALSE(st.ok()) << text;
  EXPECT_EQ(items, std::vector<int>{-1}) << "the output must be untouched on failure";
  return st.ok() ? "" : st.error().message;
}

TEST(LoadJson, ReadsAValidDocument) {
  std::vector<int> items;
  ASSERT_TRUE(LoadItems(R"({"format":"test.doc","version":1,"items":[{"n":3},{"n":4}]})", &items).ok());
  EXPECT_EQ(items, (std::vector<int>{3, 4}));
}

TEST(LoadJson, NamesThePointerAndWhatWasExpected) {
  const std::string m = MessageOf(R"({"format":"test.doc","version":1,"items":[{"n":3},{"n":"x"}]})");
  EXPECT_EQ(m, "doc.json: at /items/1/n: expected an integer in [0, 9], got \"x\"");
  EXPECT_EQ(MessageOf(R"({"format":"test.doc","version":1,"items":[{"m":3}]})"),
            "doc.json: at /items/0: missing member \"n\"");
  EXPECT_EQ(MessageOf(R"({"format":"test.doc","version":1,"items":[{"n":12}]})"),
            "doc.json: at /items/0/n: expected an integer in [0, 9], got 12");
  EXPECT_EQ(MessageOf(R"({"format":"test.doc","version":1,"items":{}})"),
            "doc.json: at /items: expected an array, got an empty object");
}

TEST(LoadJson, ReportsParseErrorsWithLineAndColumn) {
  const std::string m = MessageOf("{\n  \"format\": \"test.doc\",\n  \"version\": 1,\n  \"items\": [\n");
  EXPECT_NE(m.find("doc.json: line 5"), std::string::npos) << m;
  EXPECT_NE(m.find("not valid JSON"), std::string::npos) << m;
  EXPECT_NE(MessageOf("{\"version\": NaN}").find("line 1, column 13"), std::string::npos);
  EXPECT_EQ(MessageOf("  \n"), "doc.json: the file is empty; expected a JSON document");
}

TEST(LoadJson, ChecksFormatAndVersion) {
  EXPECT_EQ(MessageOf(R"({"format":"other","version":1,"items":[]})"),
            "doc.json: at /format: expected \"test.doc\", got \"other\"");
  EXPECT_EQ(MessageOf(R"({"format":"test.doc","version":2,"items":[]})"),
            "doc.json: at /version: version 2 is newer than this build reads (up to 1)");
  EXPECT_EQ(MessageOf(R"({"format":"test.doc","version":0,"items":[]})"),
            "doc.json: at /version: expected an integer in [1, 2147483647], got 0");
  EXPECT_EQ(MessageOf(R"([1,2])"), "doc.json: at /: expected an Apprentice file (a JSON object), got [1,2]");
}

TEST(LoadJson, TruncatedFilesFailCleanly) {
  const std::string full = R"({"format":"test.doc","version":1,"items":[{"n":3},{"n":4}]})";
  for (size_t cut = 0; cut < full.size(); ++cut) MessageOf(full.substr(0, cut));
}

TEST(LoadJson, HugeNumbersAndDeepNestingFailCleanly) {
  // issue 19: nlohmann reports 1e999 as out_of_range (not a parse error); it must not escape
  const std::string huge = MessageOf(R"({"format": "test.doc", "version": 1, "items": [{"n": 1e999}]})");
  EXPECT_NE(huge.find("doc.json: not valid JSON"), std::string::npos) << huge;
  EXPECT_NE(huge.find("1e999"), std::string::npos) << huge;
  EXPECT_NE(MessageOf("1e999").find("doc.json"), std::string::npos);
  // deep nesting is refused before parsing (describing it would recurse once per level and
  // overflow the stack under AddressSanitizer), with the place of the first bracket too deep
  const std::string deep = std::string(10000, '[') + std::string(10000, ']');
  const std::string deep_message = MessageOf(deep);
  EXPECT_NE(deep_message.find("doc.json: line 1, column 257"), std::string::npos) << deep_message;
  EXPECT_NE(deep_message.find("nested deeper than 256 levels"), std::string::npos) << deep_message;
  std::string objects;
  for (int k = 0; k < 100000; ++k) objects += "{\"a\":";
  EXPECT_NE(MessageOf(objects + "1" + std::string(100000, '}')).find("nested deeper than 256"), std::string::npos);
  // brackets inside strings do not count, and 256 levels are fine (refused later as no object)
  const std::string in_string = "{\"format\": \"" + std::string(1000, '[') + "\\\"" + std::string(1000, '{') + "\"}";
  EXPECT_EQ(MessageOf(in_string).find("nested deeper"), std::string::npos) << MessageOf(in_string);
  const std::string at_limit = std::string(256, '[') + std::string(256, ']');
  EXPECT_NE(MessageOf(at_limit).find("doc.json: at /"), std::string::npos) << MessageOf(at_limit);
}

TEST(LoadJsonDocument, MissingFileIsAnError) {
  Status st = LoadJsonDocument("/nonexistent/x.json", [](const JsonCursor&) {});
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("/nonexistent/x.json: cannot open"), std::string::npos);
}

TEST(WriteFileAtomic, ReplacesTheFileAndLeavesNoTemporary) {
  JsonTempDir dir;
  const std::string path = (dir.path / "a.json").string();
  ASSERT_TRUE(WriteFileAtomic(path, "old").ok());
  ASSERT_TRUE(WriteFileAtomic(path, "new contents").ok());
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "new contents");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.path)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(WriteFileAtomic, FailureKeepsTheOldFile) {
  JsonTempDir dir;
  const std::string path = (dir.path / "keep.json").string();
  ASSERT_TRUE(WriteFileAtomic(path, "precious").ok());
  // a folder where the file should go cannot be replaced by rename
  const std::string blocked = (dir.path / "sub").string();
  fs::create_directory(blocked);
  EXPECT_FALSE(WriteFileAtomic(blocked, "x").ok());
  EXPECT_FALSE(WriteFileAtomic((dir.path / "missing" / "f.json").string(), "x").ok());
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "precious");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.path)) files += e.is_regular_file();
  EXPECT_EQ(files, 1) << "no temporary file may be left behind";
}

}  // namespace
}  // namespace apprentice::engine
