// The workspace's dispatch to a Task (gui/task_session.h), with a fake session whose runs are
// the gridworld's: files, undo, dirty and presets go to the session; its learner catalog replaces
// the registry's; a change of its document version makes the run stale; leaving it brings the
// gridworld's document back untouched.

#include <gtest/gtest.h>

#include "tasks/gridworld/learning.h"
#include "gui/task_views.h"
#include "tasks/registry.h"
#include "gui/workspace.h"
#include "tests/gui/gridworld_of.h"
#include "tasks/gridworld/gridworld.h"

namespace apprentice::gui {
namespace {

namespace ln = learners;

class FakeSession final : public Task {
 public:
  FakeSession() {
    doc.world = gw::ToyNavigationWorld();
    mdp = std::make_shared<const engine::TabularMdp>(*gw::BuildMdp(doc.world));
  }
  std::string Id() const override { return "fake"; }
  std::string DocumentName() const override { return "fake world"; }
  bool Dirty() const override { return dirty; }
  std::string Path() const override { return path; }
  std::string DemonstrationsPath() const override { return ""; }
  std::vector<TaskPreset> Presets() const override { return {{"one", "One"}}; }
  Status OpenPreset(const std::string& id) override {
    if (id != "one") return Error{"no preset " + id};
    opened = id;
    return Status::Ok();
  }
  Status Open(const std::string& p) override {
    path = p;
    return Status::Ok();
  }
  Status Save(const std::string& p) override {
    saved = p;
    dirty = false;
    return Status::Ok();
  }
  Status OpenDemonstrations(const std::string&) override { return Error{"fake: no demonstrations files"}; }
  Status SaveDemonstrations(const std::string&) override { return Error{"fake: no demonstrations files"}; }
  bool CanUndo() const override { return true; }
  bool CanRedo() const override { return false; }
  std::string UndoLabel() const override { return "nudge"; }
  std::string RedoLabel() const override { return ""; }
  bool Undo() override { return ++undos, true; }
  bool Redo() override { return false; }
  uint64_t DocumentVersion() const override { return version; }
  std::array<engine::Vec2, 2> Bounds() const override { return {engine::Vec2{0, 0}, engine::Vec2{10, 7}}; }
  void Draw(engine::DrawList*) override {}
  std::string Caption() const override { return "fake"; }
  std::string StatusText() const override { return ""; }
  void PointerDown(engine::Vec2, const KeyInput&) override {}
  void PointerDrag(engine::Vec2, const KeyInput&) override {}
  void PointerUp(engine::Vec2, const KeyInput&) override {}
  void Hover(std::optional<engine::Vec2>) override {}
  void Keys(const KeyInput&, double) override {}
  void Tick(double dt) override { ticked += dt; }
  std::vector<ln::LearnerInfo> Learners() const override {
    std::vector<ln::LearnerInfo> out;
    for (const ln::LearnerInfo& info : ln::Learners())
      if (info.id == "max-margin" || info.id == "maxent") out.push_back(info);
    return out;
  }
  Result<BuiltRun> BuildRun(const ln::LearnerInfo& info, const ln::ParamValues& params) override {
    built_with = info.id;
    Result<std::unique_ptr<LearnerRun>> run = gw::BuildGridworldRun(doc, mdp, info.id, params, version);
    if (!run) return run.error();
    Result<std::unique_ptr<ln::Learner>> learner = BuildRegistryLearner(**run);
    if (!learner) return learner.error();
    if (without_mdp) (*run)->mdp.reset();  // as a task without one (this session keeps it alive)
    return BuiltRun{std::move(*run), std::move(*learner)};
  }
  std::optional<Status> Command(const std::vector<std::string>&, const CommandPaths&) override { return std::nullopt; }
  engine::Json Report() const override { return engine::Json::object(); }

  gw::Document doc;
  std::shared_ptr<const engine::TabularMdp> mdp;
  bool dirty = true;
  std::string path, saved, opened, built_with;
  int undos = 0;
  uint64_t version = 1;
  bool without_mdp = false;
  double ticked = 0.0;
};

TEST(Task, TheWorkspaceHandsDocumentOperationsToTheSession) {
  Workspace ws;
  ASSERT_TRUE(ws.OpenPreset("toy-navigation").ok());
  const std::string grid_name = ws.DocumentName();
  auto owned = std::make_unique<FakeSession>();
  FakeSession& fake = *owned;
  ws.SetTask(std::move(owned));
  EXPECT_EQ(ws.TaskId(), "fake");
  EXPECT_EQ(ws.DocumentName(), "fake world");
  EXPECT_TRUE(ws.Dirty());
  EXPECT_TRUE(ws.AnythingUnsaved());
  EXPECT_EQ(ws.UndoLabel(), "nudge");
  EXPECT_TRUE(ws.Undo());
  EXPECT_EQ(fake.undos, 1);
  ASSERT_EQ(ws.TaskPresets().size(), 1u);
  EXPECT_TRUE(ws.OpenPreset("one").ok());
  EXPECT_EQ(fake.opened, "one");
  EXPECT_FALSE(ws.OpenPreset("toy-navigation").ok());  // the gridworld's presets are not the task's
  EXPECT_TRUE(ws.SaveScenario("/tmp/fake.json").ok());
  EXPECT_EQ(fake.saved, "/tmp/fake.json");
  EXPECT_FALSE(ws.Dirty());
  EXPECT_EQ(ws.path(), "");
  EXPECT_TRUE(ws.OpenScenario("/tmp/other.json").ok());
  EXPECT_EQ(ws.path(), "/tmp/other.json");
  EXPECT_FALSE(ws.OpenDemonstrations("x").ok());
  ws.Tick(0.25f);
  EXPECT_EQ(fake.ticked, 0.25);
  // back to the gridworld: its document is the one left behind
  ws.SetTask(nullptr);
  EXPECT_EQ(ws.TaskId(), "gridworld");
  EXPECT_EQ(ws.DocumentName(), grid_name);
  EXPECT_TRUE(ws.OpenPreset("toy-navigation").ok());
}

TEST(Task, LearningUsesTheSessionsCatalogAndGoesStaleWithItsDocument) {
  Workspace ws;
  const std::string before = ws.learning().info().id;  // the registry's default (projection)
  auto owned = std::make_unique<FakeSession>();
  FakeSession& fake = *owned;
  {
    Workspace expert;  // the toy world's expert demonstration, as the Demos tab adds it
    ASSERT_TRUE(expert.OpenPreset("toy-navigation").ok());
    ASSERT_TRUE(Grid(expert).AddExpertDemo().ok());
    fake.doc = Grid(expert).doc();
  }
  ws.SetTask(std::move(owned));
  Learning& L = ws.learning();
  ASSERT_EQ(L.catalog().size(), 2u);
  EXPECT_EQ(L.info().id, "max-margin") << "projection is not offered, so the first learner is selected";
  EXPECT_NE(before, L.info().id);
  const Status refused = L.SelectLearner("projection");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("max-margin, maxent"), std::string::npos) << refused.error().message;
  ASSERT_TRUE(L.SelectLearner("maxent").ok());
  ASSERT_TRUE(ws.LearnIterations(2, 60.0).ok());
  EXPECT_EQ(fake.built_with, "maxent");
  EXPECT_EQ(L.records().size(), 2u);
  EXPECT_TRUE(ws.overlays().learned_path) << "a task's run shows its planned behaviour";
  EXPECT_FALSE(L.stale());
  ++fake.version;  // the session's document changed
  ws.Update();
  EXPECT_TRUE(L.stale());
  // leaving the task resets the run and restores the gridworld's catalog (the toy world: every
  // learner but MWAL, whose more-is-better assumption its cost features break)
  ws.SetTask(nullptr);
  EXPECT_FALSE(L.HasRun());
  EXPECT_EQ(L.catalog().size() + 1, ln::Learners().size());
}

TEST(Task, WithoutAnMdpTheMetricsAreTheLearnersOwnDistanceToMuE) {
  Workspace ws;
  auto owned = std::make_unique<FakeSession>();
  FakeSession& fake = *owned;
  {
    Workspace expert;
    ASSERT_TRUE(expert.OpenPreset("toy-navigation").ok());
    ASSERT_TRUE(Grid(expert).AddExpertDemo().ok());
    fake.doc = Grid(expert).doc();
  }
  fake.without_mdp = true;
  ws.SetTask(std::move(owned));
  Learning& L = ws.learning();
  ASSERT_TRUE(L.SelectLearner("max-margin").ok());
  ASSERT_TRUE(ws.LearnRun().ok());
  ASSERT_TRUE(L.WaitFinished(60.0).ok());
  ASSERT_NE(L.run(), nullptr);
  ASSERT_EQ(L.run()->mdp, nullptr);
  const Result<ln::LearnedMetrics> m = L.Metrics(*L.run());
  ASSERT_TRUE(m.ok()) << m.error().message;
  const ln::LearnedResult& learned = L.run()->snapshot->learned;
  ASSERT_EQ(learned.mu_mix.size(), L.run()->mu_expert.size());
  EXPECT_DOUBLE_EQ(m->mu_distance_l2, (L.run()->mu_expert - learned.mu_mix).norm());
  EXPECT_DOUBLE_EQ(m->mu_distance_linf, (L.run()->mu_expert - learned.mu_mix).cwiseAbs().maxCoeff());
  EXPECT_FALSE(m->has_truth) << "no MDP: no value or policy agreement";
}

TEST(Task, TheRegistryListsEveryTask) {
  for (const char* id : {"gridworld", "parking-lot", "terrain"}) {
    const tasks::TaskInfo* info = tasks::FindTask(id);
    ASSERT_NE(info, nullptr) << id;
    std::unique_ptr<Task> session = info->make();
    ASSERT_NE(session, nullptr) << id;
    EXPECT_EQ(session->Id(), id);
    EXPECT_FALSE(session->Dirty()) << id << ": a fresh session has nothing to save";
    EXPECT_FALSE(session->Presets().empty()) << id;
    EXPECT_FALSE(TaskViews(id).empty()) << id;
  }
  EXPECT_EQ(tasks::FindTask("nope"), nullptr);
  EXPECT_EQ(tasks::TaskIds(), "gridworld, parking-lot, terrain, highway, routes, helicopter");  // the highway and the helicopter register no views (the shared Learn tab)
}

}  // namespace
}  // namespace apprentice::gui
