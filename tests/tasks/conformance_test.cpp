// The conformance suite (issue 11): every task of the registry (tasks/registry.h) passes the same
// checks (conformance_checks.h), with no line per task, so a task registered tomorrow is checked by
// this file unchanged; ConformanceRegistry.EveryTaskHasAFactory makes sure none is left out.
// A deliberately broken test-only task, registered here as a TaskInfo of its own, fails every
// check: the suite can fail.

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "conformance_checks.h"

namespace apprentice::tasks::conformance {
namespace {

std::vector<const TaskInfo*> TasksWithFactory() {
  std::vector<const TaskInfo*> out;
  for (const TaskInfo& t : Tasks())
    if (t.make) out.push_back(&t);
  return out;
}

std::string TestName(const ::testing::TestParamInfo<const TaskInfo*>& p) {
  std::string name = p.param->id;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

class Conformance : public ::testing::TestWithParam<const TaskInfo*> {};

TEST_P(Conformance, EveryPresetOpensAndAnUnknownOneKeepsTheDocument) { EXPECT_TRUE(CheckPresets(*GetParam())); }

TEST_P(Conformance, SaveOpenSaveIsByteIdentical) {
  TempDir dir;
  EXPECT_TRUE(CheckRoundTrip(*GetParam(), dir));
}

TEST_P(Conformance, UndoAfterEachKindOfEditRestoresTheDocument) {
  TempDir dir;
  const ::testing::AssertionResult r = CheckUndo(*GetParam(), dir);
  EXPECT_TRUE(r);
  if (r) std::cout << r.message() << "\n";  // where each kind of edit was made
}

TEST_P(Conformance, DrawIsNonEmptyAndFinite) { EXPECT_TRUE(CheckDraw(*GetParam())); }

TEST_P(Conformance, EveryLearnerRunsTwoIterationsWithFiniteRecords) {
  const ::testing::AssertionResult r = CheckLearners(*GetParam());
  EXPECT_TRUE(r);
  if (r) std::cout << r.message() << "\n";  // the records of each learner
}

TEST_P(Conformance, SeededRolloutsRepeat) {
  std::string offered;
  EXPECT_TRUE(CheckEnvironment(*GetParam(), &offered));
  // not offered is not skipped: the property says what was checked
  RecordProperty("imitation", offered);
  std::cout << GetParam()->id << " offers for imitation learning: " << offered << "\n";
}

TEST_P(Conformance, CorruptFilesFailNamingTheFileAndKeepTheDocument) {
  TempDir dir;
  EXPECT_TRUE(CheckCorruptFiles(*GetParam(), dir));
}

INSTANTIATE_TEST_SUITE_P(Registry, Conformance, ::testing::ValuesIn(TasksWithFactory()), TestName);

TEST(ConformanceRegistry, EveryTaskHasAFactory) {
  std::string skipped;
  for (const TaskInfo& t : Tasks())
    if (!t.make) skipped += (skipped.empty() ? "" : ", ") + t.id;
  EXPECT_EQ(skipped, "") << "registered without a factory, so not checked by this suite";
  EXPECT_EQ(TasksWithFactory().size(), Tasks().size());
}

// ---- a deliberately broken task: every check must fail on it ----

class BrokenEnvironment final : public imitation::Environment {
 public:
  const imitation::ActionSpace& Actions() const override { return space_; }
  const std::vector<std::string>& ObservationNames() const override { return names_; }
  void Reset(uint64_t) override { t_ = 0; }
  Eigen::VectorXd Observe() const override { return Eigen::VectorXd::Zero(1); }
  imitation::StepOutcome Step(const imitation::Action&) override { return {++t_ >= 10, false, false}; }
  std::unique_ptr<Environment> Clone() const override { return std::make_unique<BrokenEnvironment>(*this); }
  int MaxSteps() const override { return 10; }
  uint64_t StateDigest() const override { return static_cast<uint64_t>(t_) + 1000 * ++calls_; }  // not a state
  void Draw(engine::DrawList*) const override {}

 private:
  imitation::ActionSpace space_{2, {"a", "b"}, {}, {}};
  std::vector<std::string> names_{"x"};
  int t_ = 0;
  mutable uint64_t calls_ = 0;
};

// Saves a counter (never the same bytes twice), does not undo, draws NaN, changes its document on
// an unknown preset and on a bad file (whose message does not name it), offers no learner, and
// its environment's digest is not a function of its state.
class BrokenTask final : public Task {
 public:
  std::string Id() const override { return "broken"; }
  std::string DocumentName() const override { return "broken"; }
  bool Dirty() const override { return dirty_; }
  std::string Path() const override { return path_; }
  std::string DemonstrationsPath() const override { return ""; }
  std::vector<TaskPreset> Presets() const override { return {{"one", "One"}}; }
  Status OpenPreset(const std::string& id) override {
    ++version_;
    if (id != "one") return Error{"no preset"};
    dirty_ = false;
    return Status::Ok();
  }
  Status Open(const std::string& path) override {
    if (ReadBytes(path).rfind("{\"value\": ", 0) == 0) return path_ = path, dirty_ = false, Status::Ok();
    return ++version_, Error{"cannot read it"};
  }
  Status Save(const std::string& path) override {
    std::ofstream(path) << "{\"value\": " << value_ << ", \"saves\": " << ++saves_ << "}\n";
    path_ = path, dirty_ = false;
    return Status::Ok();
  }
  Status OpenDemonstrations(const std::string&) override { return ++version_, Error{"cannot read it"}; }
  Status SaveDemonstrations(const std::string&) override { return Error{"none"}; }
  bool CanUndo() const override { return edits_ > 0; }
  bool CanRedo() const override { return false; }
  std::string UndoLabel() const override { return edits_ > 0 ? "nudge" : ""; }
  std::string RedoLabel() const override { return ""; }
  bool Undo() override { return edits_ > 0 && (--edits_, ++version_, true); }  // keeps value_
  bool Redo() override { return false; }
  uint64_t DocumentVersion() const override { return version_; }
  std::vector<std::string> EditKinds() const override { return {"nudge"}; }
  Status ApplyEdit(const std::string& kind, uint64_t) override {
    if (kind != "nudge") return Error{"no edit " + kind};
    ++value_, ++edits_, ++version_, dirty_ = true;
    return Status::Ok();
  }
  std::array<engine::Vec2, 2> Bounds() const override { return {engine::Vec2{0, 0}, engine::Vec2{0, 0}}; }
  void Draw(engine::DrawList* out) override { out->discs.push_back({{std::nanf(""), 0}, 1}); }
  std::string Caption() const override { return ""; }
  std::string StatusText() const override { return ""; }
  void PointerDown(engine::Vec2, const KeyInput&) override {}
  void PointerDrag(engine::Vec2, const KeyInput&) override {}
  void PointerUp(engine::Vec2, const KeyInput&) override {}
  void Hover(std::optional<engine::Vec2>) override {}
  void Keys(const KeyInput&, double) override {}
  void Tick(double) override {}
  std::vector<learners::LearnerInfo> Learners() const override { return {}; }
  Result<learners::BuiltRun> BuildRun(const learners::LearnerInfo&, const learners::ParamValues&) override {
    return Error{"no learners"};
  }
  std::unique_ptr<imitation::Environment> MakeEnvironment() const override {
    return std::make_unique<BrokenEnvironment>();
  }
  std::optional<Status> Command(const std::vector<std::string>&, const CommandPaths&) override { return std::nullopt; }
  engine::Json Report() const override { return engine::Json::object(); }

 private:
  int value_ = 0, edits_ = 0, saves_ = 0;
  uint64_t version_ = 1;
  bool dirty_ = false;
  std::string path_;
};

std::unique_ptr<Task> MakeBrokenTask() { return std::make_unique<BrokenTask>(); }

TEST(ConformanceBrokenTask, FailsEveryCheck) {
  const TaskInfo broken{"broken", "Broken (test only)", &MakeBrokenTask};
  TempDir dir;
  std::string offered;
  const std::pair<const char*, ::testing::AssertionResult> results[] = {
      {"presets", CheckPresets(broken)},
      {"round trip", CheckRoundTrip(broken, dir)},
      {"undo", CheckUndo(broken, dir)},
      {"draw", CheckDraw(broken)},
      {"learners", CheckLearners(broken)},
      {"environment", CheckEnvironment(broken, &offered)},
      {"corrupt files", CheckCorruptFiles(broken, dir)},
  };
  for (const auto& [check, result] : results) {
    EXPECT_FALSE(result) << check << " passes the broken task";
    std::cout << check << " fails the broken task: " << result.message() << "\n";
    EXPECT_NE(std::string(result.message()), "") << check << " fails without saying why";
  }
  EXPECT_EQ(offered, "environment");
}

}  // namespace
}  // namespace apprentice::tasks::conformance
