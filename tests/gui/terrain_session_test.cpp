// The terrain session (gui/sessions/terrain_session.h) without GL: one undo step per brush drag
// with exact restoration, primitives, PNG import errors that keep the document, the body path and
// labelling refusals, BuildRun's messages, a short HAL run that DrawLearned shows, and the key
// demo of Kolter, Abbeel & Ng: weights learned on the training board cross a test terrain the flat
// weights fail on (docs/terrain.md: test-rocks, flat 0/5, every learned variant 5/5 at 60 iterations).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stop_token>

#include "gui/image_io.h"
#include "tasks/terrain/session.h"
#include "tasks/terrain/features.h"

namespace apprentice::gui {
namespace {

namespace fs = std::filesystem;
namespace tr = tasks::terrain;
using namespace tasks::terrain;
using learners::BuiltRun;
using engine::KeyInput;
using tasks::CommandPaths;

fs::path TempDir() {
  const fs::path d = fs::temp_directory_path() / ("terrain_session_test_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

const learners::LearnerInfo& Info(const TerrainTask& s, const std::string& id, std::vector<learners::LearnerInfo>* keep) {
  *keep = s.Learners();
  for (const auto& i : *keep)
    if (i.id == id) return i;
  ADD_FAILURE() << "no learner " << id;
  return keep->front();
}

TEST(TerrainSession, OpensTheTrainingBoardWithItsDemonstration) {
  TerrainTask s;
  EXPECT_EQ(s.map().name, "training");
  EXPECT_EQ(s.map().width, 256);
  EXPECT_GE(s.demonstration().body_path.size(), 2u);
  EXPECT_EQ(s.demonstration().labels.size(), 20u);
  EXPECT_FALSE(s.Dirty());
  EXPECT_NE(s.Caption().find("5.12 × 5.12 m"), std::string::npos) << s.Caption();
  EXPECT_NE(s.Caption().find("256 × 256 cells"), std::string::npos) << s.Caption();
  EXPECT_FALSE(s.OpenPreset("nope"));
  EXPECT_EQ(s.map().name, "training");
}

TEST(TerrainSession, BrushDragIsOneUndoStepAndUndoRestoresTheExactHeights) {
  TerrainTask s;
  const std::vector<float> before = s.map().heights;
  const uint64_t v0 = s.DocumentVersion();
  s.SetTool(TerrainTool::kRaise);
  {  // the brush's circle under the pointer
    engine::DrawList plain, hovered;
    s.Hover(std::nullopt);
    s.Draw(&plain);
    s.Hover(s.ToWorld({1.0, 1.0}));
    s.Draw(&hovered);
    EXPECT_EQ(hovered.polylines.size(), plain.polylines.size() + 1);
    s.Hover(std::nullopt);
  }
  s.brush().radius = 0.2;
  s.brush().strength = 0.03;
  s.PointerDownMetres({1.0, 1.0});
  for (int k = 1; k <= 10; ++k) s.PointerDragMetres({1.0 + 0.15 * k, 1.0 + 0.05 * k});
  s.PointerUpMetres({2.5, 1.5});
  EXPECT_EQ(s.UndoDepth(), 1u);
  EXPECT_EQ(s.UndoLabel(), "raise");
  EXPECT_GT(s.DocumentVersion(), v0);
  EXPECT_TRUE(s.Dirty());
  const std::vector<float> after = s.map().heights;
  ASSERT_NE(after, before);
  // the dabs along the drag reached its far end
  const tr::CellIndex far = s.map().CellOf({2.4, 1.45});
  const size_t at = static_cast<size_t>(far.i + s.map().width * far.j);
  EXPECT_GT(after[at], before[at] + 0.005f);
  ASSERT_TRUE(s.Undo());
  EXPECT_EQ(s.map().heights, before);
  EXPECT_FALSE(s.Dirty());
  ASSERT_TRUE(s.Redo());
  EXPECT_EQ(s.map().heights, after);
  // one undo history over heights and the demonstration, in order
  EXPECT_FALSE(s.AddWaypoint({0.5, 0.5}));  // the path has labels: a stray click keeps them
  s.ClearPath();
  ASSERT_TRUE(s.AddWaypoint({0.5, 0.5}));
  EXPECT_EQ(s.UndoLabel(), "add waypoint");
  ASSERT_TRUE(s.Undo());
  ASSERT_TRUE(s.Undo());
  EXPECT_EQ(s.demonstration().labels.size(), 20u);  // clearing dropped the labels; undo brings them back
  ASSERT_TRUE(s.Undo());
  EXPECT_EQ(s.map().heights, before);
}

TEST(TerrainSession, PrimitivesStampTheirRectangleAsOneUndoStepEach) {
  TerrainTask s;
  const std::vector<float> before = s.map().heights;
  const TerrainTool tools[] = {TerrainTool::kStep, TerrainTool::kStairs, TerrainTool::kRamp, TerrainTool::kRocks,
                               TerrainTool::kGap};
  size_t depth = 0;
  for (TerrainTool t : tools) {
    s.SetTool(t);
    const std::vector<float> prev = s.map().heights;
    s.PointerDownMetres({1.0, 1.0});
    s.PointerDragMetres({1.8, 1.6});
    s.PointerUpMetres({2.0, 1.8});
    EXPECT_EQ(s.UndoDepth(), ++depth) << TerrainToolName(t);
    EXPECT_NE(s.map().heights, prev) << TerrainToolName(t);
    // outside the rectangle nothing moved
    EXPECT_EQ(s.map().At(200, 200), prev[200 + 256 * 200]) << TerrainToolName(t);
  }
  // the gap is below everything that was in the rectangle
  const tr::CellIndex c = s.map().CellOf({1.5, 1.4});
  EXPECT_LT(s.map().At(c.i, c.j), before[static_cast<size_t>(c.i + 256 * c.j)] - 0.04);
  // a click without a drag stamps nothing
  s.PointerDownMetres({3.0, 3.0});
  s.PointerUpMetres({3.0, 3.0});
  EXPECT_EQ(s.UndoDepth(), depth);
  while (s.Undo()) {
  }
  EXPECT_EQ(s.map().heights, before);
}

TEST(TerrainSession, PngImportRefusesEightBitAndNonSquareImagesAndKeepsTheDocument) {
  TerrainTask s;
  const fs::path dir = TempDir();
  // an 8-bit RGBA image
  Image img;
  img.width = img.height = 8;
  img.rgba.assign(8 * 8 * 4, 128);
  ASSERT_TRUE(WritePng((dir / "eight.png").string(), img));
  // a non-square 16-bit height map
  ASSERT_TRUE(tr::ExportPng((dir / "wide.png").string(), tr::HeightMap::Flat(16, 8, 0.02, 0.1f)));
  s.SetTool(TerrainTool::kRaise);
  s.PointerDownMetres({1, 1});
  s.PointerUpMetres({1, 1});
  const std::vector<float> edited = s.map().heights;
  for (const char* f : {"eight.png", "wide.png"}) {
    Status st = s.Open((dir / f).string());
    ASSERT_FALSE(st) << f;
    EXPECT_NE(st.error().message.find(f), std::string::npos) << st.error().message;
    EXPECT_EQ(s.map().heights, edited);
    EXPECT_EQ(s.demonstration().labels.size(), 20u);
    EXPECT_TRUE(s.CanUndo());
  }
  // a round trip through a 16-bit PNG keeps the heights to the PNG's resolution
  ASSERT_TRUE(s.Save((dir / "board.png").string()));
  ASSERT_TRUE(s.Open((dir / "board.png").string()));
  const auto [lo, hi] = s.map().Range();
  for (size_t k = 0; k < edited.size(); k += 97) EXPECT_NEAR(s.map().heights[k], edited[k], (hi - lo) / 65535.0 + 1e-6);
  EXPECT_TRUE(s.Dirty());  // an import is unsaved until saved as JSON
  ASSERT_TRUE(s.Save((dir / "board.json").string()));
  EXPECT_FALSE(s.Dirty());
  fs::remove_all(dir);
}

TEST(TerrainSession, ATerrainFileWithANanHeightIsRefusedAndTheDocumentKept) {
  TerrainTask s;
  const fs::path dir = TempDir();
  // NaN cannot be written in JSON: it serialises to null
  engine::Json j = engine::Json::parse(tr::SerializeTerrain(tr::HeightMap::Flat(4, 4, 0.02)));
  j["heights"][0][1] = nullptr;
  std::ofstream((dir / "nan.json").string()) << j.dump();
  Status st = s.Open((dir / "nan.json").string());
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("nan.json"), std::string::npos) << st.error().message;
  EXPECT_NE(st.error().message.find("/heights/0/1"), std::string::npos) << st.error().message;
  EXPECT_EQ(s.map().name, "training");
  EXPECT_EQ(s.demonstration().labels.size(), 20u);
  fs::remove_all(dir);
}

TEST(TerrainSession, DemonstrationFilesAreValidatedAgainstTheMap) {
  TerrainTask s;
  const fs::path dir = TempDir();
  ASSERT_TRUE(s.SaveDemonstrations((dir / "demo.json").string()));
  ASSERT_TRUE(s.OpenDemonstrations((dir / "demo.json").string()));
  EXPECT_EQ(s.demonstration().labels.size(), 20u);
  // the same demonstration on a smaller map: its path runs off it
  ASSERT_TRUE(tr::SaveTerrain((dir / "small.json").string(), tr::HeightMap::Flat(64, 64, 0.02)));
  ASSERT_TRUE(s.Open((dir / "small.json").string()));
  Status st = s.OpenDemonstrations((dir / "demo.json").string());
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("demo.json"), std::string::npos) << st.error().message;
  EXPECT_TRUE(s.demonstration().body_path.empty());
  fs::remove_all(dir);
}

TEST(TerrainSession, AWaypointOffTheMapIsRefused) {
  TerrainTask s;
  s.ClearPath();
  Status st = s.AddWaypoint({-0.2, 1.0});
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("off the map"), std::string::npos);
  EXPECT_TRUE(s.demonstration().body_path.empty());
  // with the mouse: a message, no waypoint
  s.SetTool(TerrainTool::kPath);
  s.PointerDownMetres({6.0, 1.0});
  s.PointerUpMetres({6.0, 1.0});
  EXPECT_TRUE(s.demonstration().body_path.empty());
  EXPECT_TRUE(s.last_message().error);
  s.PointerDownMetres({0.5, 1.0});
  s.PointerDownMetres({4.5, 1.2});
  EXPECT_EQ(s.demonstration().body_path.size(), 2u);
  KeyInput back;
  back.pressed = {259};  // Backspace
  s.Keys(back, 0.016);
  EXPECT_EQ(s.demonstration().body_path.size(), 1u);
}

TEST(TerrainSession, LabellingRefusesCellsOutsideTheAreaAndSkipsAndUndoes) {
  TerrainTask s;
  ASSERT_TRUE(s.BeginLabelling());
  const tr::LabelSession* ls = s.label_session();
  ASSERT_NE(ls, nullptr);
  const tr::NominalStep first = ls->Current();
  const int r = s.quadruped().search_radius;
  Status st = s.LabelCell({first.nominal.i + r + 1, first.nominal.j});
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("outside the search area"), std::string::npos) << st.error().message;
  EXPECT_EQ(ls->Index(), 0u);
  EXPECT_EQ(ls->NumLabels(), 0u);
  ASSERT_TRUE(s.LabelCell({first.nominal.i + 1, first.nominal.j}));
  EXPECT_EQ(ls->Index(), 1u);
  EXPECT_TRUE(s.SkipStep());
  EXPECT_EQ(ls->Index(), 2u);
  EXPECT_TRUE(s.UnlabelStep());
  EXPECT_EQ(ls->Index(), 1u);
  EXPECT_EQ(ls->NumLabels(), 1u);
  EXPECT_NE(s.LabelCounter().find("label 2 of ~20 · step 2 of "), std::string::npos) << s.LabelCounter();
  engine::DrawList dl;
  s.Draw(&dl);
  EXPECT_FALSE(dl.polygons.empty());  // the robot at the step
  ASSERT_TRUE(s.FinishLabelling());
  EXPECT_EQ(s.demonstration().labels.size(), 1u);
  EXPECT_EQ(s.UndoLabel(), "label footsteps");
  ASSERT_TRUE(s.Undo());
  EXPECT_EQ(s.demonstration().labels.size(), 20u);
}

TEST(TerrainSession, BuildRunSaysWhatIsMissing) {
  TerrainTask s;
  std::vector<learners::LearnerInfo> keep;
  s.ClearPath();
  Result<BuiltRun> r = s.BuildRun(Info(s, "hal", &keep), {});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("draw one (Demonstrate tab"), std::string::npos) << r.error().message;
  ASSERT_TRUE(s.Undo());  // the path and labels back
  ASSERT_TRUE(s.BeginLabelling());
  ASSERT_TRUE(s.FinishLabelling());  // no labels
  r = s.BuildRun(Info(s, "hal-footsteps", &keep), {});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("no footstep labels"), std::string::npos) << r.error().message;
  EXPECT_TRUE(s.BuildRun(Info(s, "hal-body", &keep), {{"iterations", 3}}));
}

TEST(TerrainSession, AShortHalRunGivesRecordsThatDrawLearnedShows) {
  TerrainTask s;
  std::vector<learners::LearnerInfo> keep;
  Result<BuiltRun> built = s.BuildRun(Info(s, "hal", &keep), {{"iterations", 4}});
  ASSERT_TRUE(built) << built.error().message;
  EXPECT_EQ(built->run->feature_names.size(), static_cast<size_t>(tr::kNumWeights));
  EXPECT_NEAR(built->run->mu_expert[tr::kBias], 1.0, 1e-9);  // per metre, as the records' μ
  EXPECT_EQ(built->run->document_version, s.DocumentVersion());
  std::stop_source stop;
  while (!built->learner->Done()) ASSERT_TRUE(built->learner->Step(stop.get_token()));
  const auto& history = built->learner->History();
  ASSERT_EQ(history.size(), 4u);
  EXPECT_NEAR(history.back()->mu[tr::kBias], 1.0, 1e-9);
  engine::DrawList dl;
  s.DrawLearned(*built->run, history.back(), &dl);
  EXPECT_EQ(dl.fields.size(), 1u);       // the learned foothold cost
  EXPECT_FALSE(dl.polygons.empty());     // the robot at the end of the planned crossing
  EXPECT_FALSE(dl.polylines.empty());    // its body path
  EXPECT_EQ(s.learned_box()->Get().iterations, 4);
  EXPECT_EQ(s.learned_box()->Get().learner, "hal");
}

TEST(TerrainSession, LearnedWeightsCrossATestTerrainTheFlatWeightsFailOn) {
  TerrainTask s;
  ASSERT_FALSE(s.Cross(true));  // nothing learned yet
  {
    std::vector<learners::LearnerInfo> keep;
    Result<BuiltRun> built = s.BuildRun(Info(s, "hal", &keep), {{"iterations", 60}});
    ASSERT_TRUE(built) << built.error().message;
    std::stop_source stop;
    while (!built->learner->Done()) ASSERT_TRUE(built->learner->Step(stop.get_token()));
  }  // the run is gone; the session keeps its weights
  ASSERT_TRUE(s.OpenPreset("test-rocks"));
  ASSERT_TRUE(s.Cross(true, 2));
  ASSERT_TRUE(s.WaitCrossings(60));
  ASSERT_TRUE(s.crossing());
  EXPECT_TRUE(s.crossing()->execution.success) << s.CrossingResult();
  EXPECT_TRUE(s.crossing()->playing);
  for (int k = 0; k < 5; ++k) s.Tick(0.05);
  EXPECT_NEAR(s.crossing()->position, 2.0, 1e-9);  // eight steps a second
  ASSERT_TRUE(s.Cross(false, 2));
  ASSERT_TRUE(s.WaitCrossings(60));
  EXPECT_FALSE(s.crossing()->execution.success) << s.CrossingResult();
  EXPECT_GT(s.crossing()->execution.bad_footholds, 2);
  ASSERT_TRUE(s.previous_crossing());  // the learned crossing stays beside the flat one
  EXPECT_TRUE(s.previous_crossing()->execution.success);
  EXPECT_NE(s.PreviousResult().find("crossed"), std::string::npos) << s.PreviousResult();
  ASSERT_TRUE(s.CompareCrossings());
  ASSERT_TRUE(s.WaitCrossings(120));
  ASSERT_EQ(s.comparison().size(), 2u);
  EXPECT_EQ(s.comparison()[0].successes, 5) << s.comparison()[0].weights_name;
  EXPECT_EQ(s.comparison()[1].successes, 0);
  engine::Json report = s.Report();
  EXPECT_EQ(report["terrain"]["name"], "test-rocks");
  EXPECT_EQ(report["learned"]["iterations"], 60);
  EXPECT_EQ(report["crossing"]["weights"], "flat");
}

TEST(TerrainSession, TheCrossToolTakesAClickedStartAndGoal) {
  TerrainTask s;
  ASSERT_TRUE(s.OpenPreset("test-stairs"));
  s.SetTool(TerrainTool::kCross);
  s.PointerDownMetres({0.4, 1.0});
  s.PointerUpMetres({0.4, 1.0});
  s.PointerDownMetres({4.7, 4.0});
  s.PointerUpMetres({4.7, 4.0});
  ASSERT_TRUE(s.cross_start() && s.cross_goal());
  ASSERT_TRUE(s.Cross(false));
  ASSERT_TRUE(s.WaitCrossings(60));
  EXPECT_NEAR(s.crossing()->start.x, 0.4, 1e-9);
  EXPECT_NEAR(s.crossing()->goal.y, 4.0, 1e-9);
  ASSERT_TRUE(s.crossing()->execution.planned);
  s.FinishCrossingAnimation();
  engine::DrawList dl;
  s.Draw(&dl);
  EXPECT_FALSE(dl.polygons.empty());  // the robot at its last step
  // an edit makes the crossing stale: it is no longer drawn
  s.SetTool(TerrainTool::kRaise);
  s.PointerDownMetres({2.0, 2.0});
  s.PointerUpMetres({2.0, 2.0});
  EXPECT_FALSE(s.CrossingCurrent());
}

TEST(TerrainSession, ScriptCommandsDriveTheTools) {
  TerrainTask s;
  const CommandPaths paths{[](const std::string& p) { return p; }, [](const std::string& p) { return p; }};
  EXPECT_FALSE(s.Command({"tool", "raise"}, paths).has_value());  // the workbench's
  EXPECT_TRUE(*s.Command({"terrain", "tool", "stairs"}, paths));
  EXPECT_EQ(s.tool(), TerrainTool::kStairs);
  EXPECT_FALSE(*s.Command({"terrain", "tool", "sideways"}, paths));
  EXPECT_FALSE(*s.Command({"terrain", "brush", "radius", "9"}, paths));
  EXPECT_TRUE(*s.Command({"terrain", "label-begin"}, paths));
  EXPECT_TRUE(*s.Command({"terrain", "label-nominal"}, paths));
  EXPECT_TRUE(*s.Command({"terrain", "skip", "3"}, paths));
  EXPECT_TRUE(*s.Command({"terrain", "expect", "labels", "1"}, paths));
  EXPECT_FALSE(*s.Command({"terrain", "expect", "labels", "2"}, paths));
  EXPECT_TRUE(*s.Command({"terrain", "label-finish"}, paths));
  EXPECT_TRUE(*s.Command({"terrain", "expect", "labels", "1"}, paths));
  EXPECT_FALSE(*s.Command({"terrain", "waypoint", "9", "1"}, paths));
}

}  // namespace
}  // namespace apprentice::gui
