#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>

#include "engine/trajectory.h"
#include "tasks/gridworld/gridworld.h"

namespace apprentice::tasks::gridworld {
namespace {

namespace fs = std::filesystem;

class GridworldFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "apprentice-gw-XXXXXX").string();
    dir_ = mkdtemp(tmpl.data());
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  // the saved toy world with one edit applied to its JSON text
  std::string EditedScenario(const std::function<void(engine::Json&)>& edit) {
    engine::Json j = ScenarioToJson(ToyNavigationWorld());
    edit(j);
    return Write("edited.json", j.dump());
  }
  std::string ScenarioError(const std::function<void(engine::Json&)>& edit) {
    const std::string path = EditedScenario(edit);
    auto r = LoadScenario(path);
    EXPECT_FALSE(r.ok());
    return r.ok() ? "" : r.error().message;
  }
  fs::path dir_;
};

TEST_F(GridworldFiles, ScenarioRoundTrips) {
  for (const GridWorld& w : {ToyNavigationWorld(), AbbeelNgWorld(5, 32, 4)}) {
    const std::string path = Path(w.name + ".json");
    ASSERT_TRUE(SaveScenario(path, w).ok());
    auto back = LoadScenario(path);
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(Digest(*back), Digest(w));
    EXPECT_EQ(back->terrain, w.terrain.empty() ? std::vector<uint8_t>(w.NumCells(), 0) : w.terrain);
    EXPECT_EQ(back->true_weights, w.true_weights);
    EXPECT_EQ(back->goal.has_value(), w.goal.has_value());
    EXPECT_EQ(back->starts, w.starts);
    EXPECT_EQ(back->name, w.name);
    EXPECT_EQ(back->terrains[0].color, w.terrains[0].color);
  }
}

TEST_F(GridworldFiles, BadScenariosNameFilePointerAndExpectation) {
  EXPECT_NE(ScenarioError([](engine::Json& j) { j["world"]["terrain"][1][2] = 9; })
                .find("edited.json: at /world/terrain/1/2: expected a terrain id in [0, 4), got 9"),
            std::string::npos);
  EXPECT_NE(ScenarioError([](engine::Json& j) { j["world"]["terrain"][0][0] = "lava"; })
                .find("at /world/terrain/0/0: expected a terrain id in [0, 4), got \"lava\""),
            std::string::npos);
  EXPECT_NE(ScenarioError([](engine::Json& j) { j["world"]["terrain"][3].erase(0); })
                .find("at /world/terrain/3: expected 10 cells (the world's width)"),
            std::string::npos);
  EXPECT_NE(ScenarioError([](engine::Json& j) { j["world"]["true_weights"].push_back(1.0); })
                .find("at /world/true_weights: expected 4 weights, one per feature"),
            std::string::npos);
  EXPECT_NE(ScenarioError([](engine::Json& j) { j["version"] = 9; }).find("at /version: version 9 is newer"),
            std::string::npos);
  EXPECT_NE(ScenarioError([](engine::Json& j) { j["task"] = "chess"; }).find("at /task: expected a known task"),
            std::string::npos);
  EXPECT_NE(ScenarioError([](engine::Json& j) { j["world"].erase("slip"); })
                .find("at /world: missing member \"slip\""),
            std::string::npos);
  EXPECT_NE(ScenarioError([](engine::Json& j) { j["world"]["slip"] = 1.5; })
                .find("at /world/slip: expected a number in [0, 1], got 1.5"),
            std::string::npos);
  EXPECT_NE(ScenarioError([](engine::Json& j) { j["world"]["goal"] = {10, 0}; })
                .find("at /world/goal: expected a cell on the 10×7 grid"),
            std::string::npos);
  EXPECT_NE(ScenarioError([](engine::Json& j) { j["world"]["terrains"][1]["name"] = "path"; })
                .find("at /world/terrains/1/name: expected a non-empty, unique terrain name"),
            std::string::npos);
}

TEST_F(GridworldFiles, TruncatedScenarioFailsWithLineAndColumn) {
  const std::string text = ScenarioToJson(ToyNavigationWorld()).dump(2);
  const std::string path = Write("cut.json", text.substr(0, text.size() / 2));
  auto r = LoadScenario(path);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("cut.json: line "), std::string::npos) << r.error().message;
}

TEST_F(GridworldFiles, FailedSaveKeepsTheOldScenario) {
  const std::string path = Path("keep.json");
  ASSERT_TRUE(SaveScenario(path, ToyNavigationWorld()).ok());
  GridWorld invalid = ToyNavigationWorld();
  invalid.num_actions = 7;
  EXPECT_FALSE(SaveScenario(path, invalid).ok());
  EXPECT_TRUE(LoadScenario(path).ok());
}

TEST_F(GridworldFiles, DemonstrationsRoundTrip) {
  const GridWorld w = ToyNavigationWorld();
  DemonstrationSet demos;
  demos.source = "human";
  demos.trajectories = {{{w.StateOf({0, 3}), w.StateOf({0, 2}), w.StateOf({0, 1})}, {3, 3}}};
  const std::string path = Path("demos.json");
  ASSERT_TRUE(SaveDemonstrations(path, w, demos).ok());
  std::string warning;
  auto back = LoadDemonstrations(path, w, &warning);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_TRUE(warning.empty());
  EXPECT_EQ(back->source, "human");
  ASSERT_EQ(back->trajectories.size(), 1u);
  EXPECT_EQ(back->trajectories[0].states, demos.trajectories[0].states);
  EXPECT_EQ(back->trajectories[0].actions, demos.trajectories[0].actions);
}

TEST_F(GridworldFiles, BadDemonstrationsAreRejectedWithTheirLocation) {
  const GridWorld w = ToyNavigationWorld();
  auto demo_error = [&](const std::string& body) {
    const std::string path = Write("d.json", R"({"format":"apprentice.demonstrations","version":1,)"
                                             R"("task":"gridworld","demonstrations":)" + body + "}");
    auto r = LoadDemonstrations(path, w);
    EXPECT_FALSE(r.ok()) << body;
    return r.ok() ? std::string() : r.error().message;
  };
  EXPECT_NE(demo_error(R"([{"cells":[[0,3],[0,2]]},{"cells":[[0,3],[-1,3]]}])")
                .find("d.json: at /demonstrations/1/cells/1: expected a cell on the 10×7 grid, got [-1,3]"),
            std::string::npos);
  EXPECT_NE(demo_error(R"([{"cells":[[0,3],[2,3]]}])")
                .find("at /demonstrations/0/cells/1: expected a cell one move from [0, 3]"),
            std::string::npos);
  EXPECT_NE(demo_error(R"([{"cells":[]}])").find("the demonstration is empty"), std::string::npos);
  EXPECT_NE(demo_error(R"([{"cells":[[0,3],[1,3]],"actions":["jump"]}])")
                .find("at /demonstrations/0/actions/0: expected an action of this world"),
            std::string::npos);
  EXPECT_NE(demo_error(R"([{"cells":[[0,3],[1,3]],"actions":["north"]}])")
                .find("the action that leads to the next cell"),
            std::string::npos);
  EXPECT_NE(demo_error(R"([{"cells":[[9,5],[9,6],[9,5]]}])").find("no step after the terminal goal"),
            std::string::npos);
}

TEST_F(GridworldFiles, DemonstrationsFromAnotherScenarioWarn) {
  GridWorld w = ToyNavigationWorld();
  DemonstrationSet demos;
  demos.trajectories = {{{w.StateOf({0, 3})}, {}}};
  const std::string path = Path("demos.json");
  ASSERT_TRUE(SaveDemonstrations(path, w, demos).ok());
  w.terrain[0] = 2;  // edit the world after recording
  std::string warning;
  ASSERT_TRUE(LoadDemonstrations(path, w, &warning).ok());
  EXPECT_NE(warning.find("different version of the scenario"), std::string::npos);
}

TEST_F(GridworldFiles, ShippedPresetsLoad) {
  int count = 0;
  for (const auto& e : fs::directory_iterator(fs::path(APPRENTICE_ASSETS_DIR) / "gridworld")) {
    if (e.path().extension() != ".json" || e.path().filename().string().find("demos") != std::string::npos)
      continue;
    auto r = LoadScenario(e.path().string());
    EXPECT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(r.ok() && BuildMdp(*r).ok());
    ++count;
  }
  EXPECT_GE(count, 2);
}

}  // namespace
}  // namespace apprentice::tasks::gridworld
