// Data sets: names, action vectors, Append, and the JSON and binary files (round trips, and
// malformed files whose messages must name the file and the place).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <cstring>
#include <fstream>
#include <functional>
#include <unistd.h>

#include "engine/imitation/dataset.h"
#include "engine/imitation/policy_parts.h"
#include "engine/json_io.h"

namespace apprentice::imitation {
namespace {

namespace fs = std::filesystem;

std::string TempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("apprentice_dataset_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

ActionSpace Discrete3() {
  ActionSpace s;
  s.discrete = 3;
  s.names = {"left", "straight", "right"};
  return s;
}

ActionSpace Continuous2() {
  ActionSpace s;
  s.names = {"steer", "speed"};
  s.low = Eigen::Vector2d(-1, -2);
  s.high = Eigen::Vector2d(1, 2);
  return s;
}

// Samples with every field varied: actors, reasons, missing `acted`, awkward doubles.
Dataset MakeData(const ActionSpace& space, int n) {
  Dataset d;
  d.actions = space;
  d.observation_names = {"ray0", "ray1", "speed"};
  for (int i = 0; i < n; ++i) {
    Sample s;
    s.observation = Eigen::Vector3d(0.1 * i, -1.0 / 3.0 * i, 1e-300 * i + 1e10);
    if (space.Discrete()) {
      s.action.index = i % 3;
      if (i % 4 != 0) s.acted.index = (i + 1) % 3;
    } else {
      s.action.value = Eigen::Vector2d(std::sin(i), 0.5 * i - 1.0 / 7.0);
      if (i % 4 != 0) s.acted.value = Eigen::Vector2d(0.25, -i / 3.0);
    }
    s.actor = static_cast<Actor>(i % 3);
    s.reason = static_cast<Reason>(i % 8);
    s.episode = i / 5;
    s.step = i % 5;
    s.position = Eigen::Vector2d(i * 0.7, -i * 1.3);
    d.samples.push_back(s);
  }
  return d;
}

void ExpectSame(const Dataset& a, const Dataset& b) {
  EXPECT_EQ(a.actions.discrete, b.actions.discrete);
  EXPECT_EQ(a.actions.names, b.actions.names);
  EXPECT_EQ(a.actions.low, b.actions.low);
  EXPECT_EQ(a.actions.high, b.actions.high);
  EXPECT_EQ(a.observation_names, b.observation_names);
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) {
    const Sample& x = a.samples[static_cast<size_t>(i)];
    const Sample& y = b.samples[static_cast<size_t>(i)];
    EXPECT_EQ(x.observation, y.observation) << "sample " << i;  // bit-identical doubles
    EXPECT_EQ(x.action, y.action) << "sample " << i;
    EXPECT_EQ(x.acted, y.acted) << "sample " << i;
    EXPECT_EQ(x.actor, y.actor);
    EXPECT_EQ(x.reason, y.reason);
    EXPECT_EQ(x.episode, y.episode);
    EXPECT_EQ(x.step, y.step);
    EXPECT_EQ(x.position, y.position);
  }
}

TEST(ImitationDataset, NamesParseBack) {
  for (Actor a : {Actor::kRobot, Actor::kExpert, Actor::kPerson}) {
    Result<Actor> back = ParseActor(ActorName(a));
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(*back, a);
  }
  for (int r = 0; r < 8; ++r) {
    Result<Reason> back = ParseReason(ReasonName(static_cast<Reason>(r)));
    ASSERT_TRUE(back.ok()) << r;
    EXPECT_EQ(static_cast<int>(*back), r);
  }
  EXPECT_STREQ(ReasonName(Reason::kNovel), "novel");
  EXPECT_FALSE(ParseActor("pilot").ok());
  EXPECT_NE(ParseReason("bored").error().message.find("novel"), std::string::npos);  // lists the known ones
}

TEST(ImitationDataset, ActionVectorsAndDistances) {
  const ActionSpace d = Discrete3();
  EXPECT_EQ(ActionVector(Action{2, {}}, d), Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(ActionDistanceSquared(Action{1, {}}, Action{1, {}}, d), 0.0);
  EXPECT_EQ(ActionDistanceSquared(Action{0, {}}, Action{2, {}}, d), 2.0);
  const ActionSpace c = Continuous2();
  Action a{-1, Eigen::Vector2d(1, 2)}, b{-1, Eigen::Vector2d(-2, 6)};
  EXPECT_EQ(ActionVector(a, c), Eigen::Vector2d(1, 2));
  EXPECT_DOUBLE_EQ(ActionDistanceSquared(a, b, c), 9.0 + 16.0);
}

TEST(ImitationDataset, ObservationsAndAppend) {
  Dataset a = MakeData(Discrete3(), 4), b = MakeData(Discrete3(), 3);
  const Eigen::MatrixXd rows = a.Observations();
  ASSERT_EQ(rows.rows(), 4);
  ASSERT_EQ(rows.cols(), 3);
  EXPECT_EQ(rows.row(2).transpose(), a.samples[2].observation);
  ASSERT_TRUE(a.Append(b).ok());
  EXPECT_EQ(a.size(), 7);
  EXPECT_EQ(a.samples[5].observation, b.samples[1].observation);

  Dataset other_names = MakeData(Discrete3(), 1);
  other_names.observation_names[0] = "ray9";
  EXPECT_FALSE(a.Append(other_names).ok());
  EXPECT_FALSE(a.Append(MakeData(Continuous2(), 1)).ok());
  EXPECT_EQ(a.size(), 7);
}

TEST(ImitationDataset, JsonRoundTripDiscreteAndContinuous) {
  for (const ActionSpace& space : {Discrete3(), Continuous2()}) {
    const Dataset data = MakeData(space, 17);
    const std::string path = TempPath(space.Discrete() ? "d.json" : "c.json");
    ASSERT_TRUE(SaveDataset(data, path).ok());
    const engine::Json root = engine::Json::parse(ReadText(path));
    EXPECT_EQ(root["format"], "apprentice-dataset");
    EXPECT_EQ(root["version"], 1);
    EXPECT_EQ(root["samples"][0]["acted"], nullptr);  // no action applied: written as null
    Result<Dataset> back = LoadDataset(path);
    ASSERT_TRUE(back.ok()) << back.error().message;
    ExpectSame(data, *back);
  }
}

TEST(ImitationDataset, BinaryRoundTripDiscreteAndContinuous) {
  for (const ActionSpace& space : {Discrete3(), Continuous2()}) {
    const Dataset data = MakeData(space, 23);
    const std::string path = TempPath(space.Discrete() ? "d.bin" : "c.bin");
    ASSERT_TRUE(SaveDataset(data, path).ok());
    // one JSON header line, then exactly 23 records of doubles
    const std::string bytes = ReadText(path);
    const size_t newline = bytes.find('\n');
    ASSERT_NE(newline, std::string::npos);
    const engine::Json header = engine::Json::parse(bytes.substr(0, newline));
    EXPECT_EQ(header["format"], "apprentice-dataset");
    EXPECT_EQ(header["sample_count"], 23);
    const size_t record = 3 + 2 * static_cast<size_t>(space.Dimensions()) + 6;
    EXPECT_EQ(bytes.size() - newline - 1, 23 * record * 8);
    Result<Dataset> back = LoadDataset(path);
    ASSERT_TRUE(back.ok()) << back.error().message;
    ExpectSame(data, *back);
  }
}

TEST(ImitationDataset, SaveIsAtomicAndRefusesInconsistentSamples) {
  Dataset data = MakeData(Discrete3(), 3);
  const std::string path = TempPath("atomic.json");
  ASSERT_TRUE(SaveDataset(data, path).ok());
  const std::string before = ReadText(path);
  data.samples[1].observation = Eigen::Vector2d(1, 2);  // 2 components, the names say 3
  Status s = SaveDataset(data, path);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("sample 1"), std::string::npos) << s.error().message;
  EXPECT_EQ(ReadText(path), before);  // the old file is untouched
}

// Writes `text` to a fresh file and expects LoadDataset to fail naming the file and `place`.
void ExpectLoadFails(const std::string& name, const std::string& text, const std::string& place) {
  const std::string path = TempPath(name);
  WriteText(path, text);
  Result<Dataset> r = LoadDataset(path);
  ASSERT_FALSE(r.ok()) << name << " loaded";
  EXPECT_NE(r.error().message.find(path), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find(place), std::string::npos) << r.error().message;
}

std::string ValidJson() {
  const std::string path = TempPath("valid.json");
  EXPECT_TRUE(SaveDataset(MakeData(Discrete3(), 4), path).ok());
  return ReadText(path);
}

std::string Edited(const std::function<void(engine::Json&)>& edit) {
  engine::Json root = engine::Json::parse(ValidJson());
  edit(root);
  return root.dump();
}

TEST(ImitationDataset, MalformedJsonNamesFileAndPlace) {
  using J = engine::Json;
  ExpectLoadFails("format.json", Edited([](J& r) { r["format"] = "apprentice-world"; }), "/format");
  ExpectLoadFails("version.json", Edited([](J& r) { r["version"] = 2; }), "/version");
  ExpectLoadFails("obs.json", Edited([](J& r) { r["samples"][2]["observation"] = J::array({1.0, 2.0}); }),
                  "/samples/2/observation");
  ExpectLoadFails("nan.json", Edited([](J& r) { r["samples"][1]["observation"][0] = "NaN"; }),
                  "/samples/1/observation/0");
  ExpectLoadFails("action.json", Edited([](J& r) { r["samples"][3]["action"] = 3; }), "/samples/3/action");
  ExpectLoadFails("actor.json", Edited([](J& r) { r["samples"][0]["actor"] = "pilot"; }), "/samples/0/actor");
  ExpectLoadFails("reason.json", Edited([](J& r) { r["samples"][1]["reason"] = 7; }), "/samples/1/reason");
  ExpectLoadFails("step.json", Edited([](J& r) { r["samples"][1]["step"] = -1; }), "/samples/1/step");
  ExpectLoadFails("space.json", Edited([](J& r) { r["actions"]["names"] = J::array({"a"}); }), "/actions/names");
  ExpectLoadFails("nosamples.json", Edited([](J& r) { r.erase("samples"); }), "samples");
  ExpectLoadFails("truncated.json", ValidJson().substr(0, 80), "line ");
  // more observation names than a policy takes (kMaxObservationSize, docs/file-formats.md), refused
  // before any sample is read: the fuzz corpus's huge-observation.json
  ExpectLoadFails("names.json", Edited([](J& r) {
                    J names = J::array();
                    for (int i = 0; i <= imitation::detail::kMaxObservationSize; ++i) names.push_back("o" + std::to_string(i));
                    r["observation_names"] = names;
                  }),
                  "/observation_names");
}

TEST(ImitationDataset, MalformedBinaryNamesFileAndPlace) {
  const std::string path = TempPath("valid.bin");
  ASSERT_TRUE(SaveDataset(MakeData(Discrete3(), 4), path).ok());
  const std::string bytes = ReadText(path);
  const size_t body = bytes.find('\n') + 1;
  const size_t record = (3 + 2 + 6) * 8;

  ExpectLoadFails("truncated.bin", bytes.substr(0, bytes.size() - 5), "body");
  ExpectLoadFails("noheader.bin", std::string(100, 'x'), "header");
  // the header promises far more samples than the body holds: refused before any allocation
  std::string huge = bytes;
  huge.replace(huge.find("\"sample_count\":4"), 16, "\"sample_count\":9999999");
  ExpectLoadFails("count.bin", huge, "sample_count");
  // an actor code of 7 in sample 2
  std::string bad_actor = bytes;
  const double seven = 7.0;
  std::memcpy(&bad_actor[body + 2 * record + (3 + 2) * 8], &seven, 8);
  ExpectLoadFails("actor.bin", bad_actor, "sample 2");
  // an action index of 1.5 in sample 1
  std::string bad_action = bytes;
  const double half = 1.5;
  std::memcpy(&bad_action[body + 1 * record + 3 * 8], &half, 8);
  ExpectLoadFails("action.bin", bad_action, "sample 1");
  std::string bad_header = bytes;
  bad_header.replace(bad_header.find("float64-le"), 10, "float32-be");
  ExpectLoadFails("encoding.bin", bad_header, "/encoding");
}

TEST(ImitationDataset, MissingFileIsAnError) {
  Result<Dataset> r = LoadDataset(TempPath("does-not-exist.json"));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("does-not-exist.json"), std::string::npos);
}

}  // namespace
}  // namespace apprentice::imitation
