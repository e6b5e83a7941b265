// The gridworld's editing, demonstrating and drawing code (tasks/gridworld/gridworld_editor.h,
// gridworld_draw.h): no GL needed.

#include <gtest/gtest.h>

#include <cmath>

#include "engine/solvers.h"
#include "tasks/gridworld/gridworld_draw.h"
#include "tasks/gridworld/gridworld_editor.h"

namespace apprentice::tasks::gridworld {
namespace {

void EngineSegmentsAreUnitLength(const engine::DrawList& list) {
  for (const auto& s : list.segments) EXPECT_FLOAT_EQ(std::abs(s.a.x - s.b.x) + std::abs(s.a.y - s.b.y), 1.0f);
}

GridWorld Small() {
  GridWorld w;
  w.width = 5;
  w.height = 4;
  w.terrains = {{"a", 0xff0000ff}, {"b", 0xff00ff00}, {"c", 0xffff0000}};
  w.terrain.assign(w.NumCells(), 0);
  return w;
}

TEST(Editor, PaintRectAndFloodFill) {
  GridWorld w = Small();
  EXPECT_TRUE(PaintCell(&w, {1, 1}, 1));
  EXPECT_FALSE(PaintCell(&w, {1, 1}, 1));
  EXPECT_FALSE(PaintCell(&w, {9, 9}, 1));
  EXPECT_FALSE(PaintCell(&w, {0, 0}, 7));
  EXPECT_TRUE(FillRect(&w, {3, 3}, {2, 2}, 2));  // corners in any order
  int c = 0;
  for (uint8_t t : w.terrain) c += t == 2;
  EXPECT_EQ(c, 4);
  // the 0-region is everything but 1 + 4 cells
  EXPECT_EQ(FloodFill(&w, {0, 0}, 1), 20 - 5);
  EXPECT_EQ(FloodFill(&w, {0, 0}, 1), 0);
  EXPECT_EQ(w.TerrainAt({4, 0}), 1);
  EXPECT_EQ(w.TerrainAt({2, 2}), 2);
}

TEST(Editor, StartGoalAndResize) {
  Document d{Small(), {}};
  EXPECT_TRUE(ToggleStart(&d.world, {0, 0}));
  EXPECT_TRUE(ToggleStart(&d.world, {4, 3}));
  EXPECT_TRUE(ToggleStart(&d.world, {0, 0}));
  ASSERT_EQ(d.world.starts.size(), 1u);
  EXPECT_TRUE(SetGoal(&d.world, {4, 3}));
  PathRecorder rec;
  rec.Click(d.world, {0, 0});
  rec.Click(d.world, {1, 1});
  d.demos.trajectories.push_back(rec.ToTrajectory(d.world));
  PaintCell(&d.world, {1, 0}, 2);
  ASSERT_TRUE(Resize(&d, 3, 3).ok());
  EXPECT_EQ(d.world.width, 3);
  EXPECT_EQ(d.world.terrain.size(), 9u);
  EXPECT_EQ(d.world.TerrainAt({1, 0}), 2);
  EXPECT_TRUE(d.world.starts.empty());  // (4, 3) fell off
  EXPECT_FALSE(d.world.goal.has_value());
  ASSERT_EQ(d.demos.trajectories.size(), 1u);  // inside: kept, re-indexed
  EXPECT_EQ(d.world.CellOf(d.demos.trajectories[0].states.back()), (Cell{1, 1}));
  EXPECT_TRUE(d.world.Validate().ok());
  EXPECT_FALSE(Resize(&d, 0, 3).ok());
}

TEST(Editor, HistoryUndoRedoAndRevisions) {
  Document doc{Small(), {}};
  EditHistory h;
  const int64_t clean = h.Revision();
  Document before = doc;
  PaintCell(&doc.world, {0, 0}, 1);
  h.Push({"paint", before, doc});
  h.Push({"nothing", doc, doc});  // no change: ignored
  EXPECT_EQ(h.UndoDepth(), 1u);
  EXPECT_NE(h.Revision(), clean);
  const int64_t painted = h.Revision();
  ASSERT_TRUE(h.Undo(&doc));
  EXPECT_EQ(doc.world.TerrainAt({0, 0}), 0);
  EXPECT_EQ(h.Revision(), clean);
  EXPECT_EQ(h.RedoLabel(), "paint");
  ASSERT_TRUE(h.Redo(&doc));
  EXPECT_EQ(doc.world.TerrainAt({0, 0}), 1);
  EXPECT_EQ(h.Revision(), painted);
  EXPECT_FALSE(h.Redo(&doc));
  // a new edit drops the redo branch
  ASSERT_TRUE(h.Undo(&doc));
  before = doc;
  PaintCell(&doc.world, {1, 0}, 2);
  h.Push({"paint b", before, doc});
  EXPECT_FALSE(h.CanRedo());
  EXPECT_NE(h.Revision(), painted);
}

TEST(Editor, HistoryIsBounded) {
  Document doc{Small(), {}};
  EditHistory h;
  for (size_t i = 0; i < EditHistory::kMaxUndo + 10; ++i) {
    Document before = doc;
    PaintCell(&doc.world, {static_cast<int>(i % 5), 0}, static_cast<int>(i % 3 == 0 ? 1 : 2));
    if (SameDocument(before, doc)) PaintCell(&doc.world, {static_cast<int>(i % 5), 0}, 0);
    h.Push({"paint", before, doc});
  }
  EXPECT_EQ(h.UndoDepth(), EditHistory::kMaxUndo);
  while (h.Undo(&doc)) {
  }
  EXPECT_EQ(h.RedoDepth(), EditHistory::kMaxUndo);
}

TEST(Demonstrate, ClicksExtendAlongShortestRoutes) {
  GridWorld w = Small();
  w.goal = Cell{4, 3};
  PathRecorder rec;
  EXPECT_EQ(rec.Click(w, {0, 0}), 1);
  EXPECT_EQ(rec.Click(w, {3, 2}), 5);  // Manhattan distance
  ASSERT_EQ(rec.Cells().size(), 6u);
  for (size_t i = 1; i < rec.Cells().size(); ++i) EXPECT_TRUE(ActionBetween(rec.Cells()[i - 1], rec.Cells()[i]).has_value());
  EXPECT_FALSE(rec.ReachedGoal(w));
  EXPECT_EQ(rec.Click(w, {4, 3}), 2);
  EXPECT_TRUE(rec.ReachedGoal(w));
  EXPECT_EQ(rec.Click(w, {0, 0}), 0);  // the episode ended
  const engine::Trajectory t = rec.ToTrajectory(w);
  EXPECT_EQ(t.states.size(), 8u);
  EXPECT_EQ(t.actions.size(), 7u);
  EXPECT_EQ(ShortestRoute(w, {2, 2}, {2, 2}).size(), 1u);
}

TEST(Demonstrate, ArrowKeysAndBackspace) {
  GridWorld w = Small();
  w.starts = {{1, 1}};
  PathRecorder rec;
  EXPECT_TRUE(rec.Step(w, 0));  // first press places the agent at the start
  EXPECT_EQ(rec.Cells().back(), (Cell{1, 1}));
  EXPECT_TRUE(rec.Step(w, 0));
  EXPECT_TRUE(rec.Step(w, 1));
  EXPECT_EQ(rec.Cells().back(), (Cell{2, 2}));
  EXPECT_TRUE(rec.Step(w, 3));
  EXPECT_TRUE(rec.Step(w, 3));
  EXPECT_FALSE(rec.Step(w, 3));  // off the grid: ignored
  EXPECT_TRUE(rec.Pop());
  EXPECT_EQ(rec.Cells().back(), (Cell{2, 1}));
}

TEST(Demonstrate, ExpertGreedyPathReachesTheToyGoalAvoidingRocks) {
  const GridWorld w = ToyNavigationWorld();
  const engine::TabularMdp mdp = *BuildMdp(w);
  const auto vi = engine::SolveValueIteration(mdp, engine::LinearReward(mdp, w.true_weights));
  const engine::Trajectory t = GreedyPath(w, vi.greedy, DefaultStart(w), 100);
  ASSERT_GE(t.states.size(), 2u);
  EXPECT_EQ(w.CellOf(t.states.back()), *w.goal);
  for (auto s : t.states) EXPECT_NE(w.terrains[w.TerrainAt(w.CellOf(s))].name, "rocks");
  EXPECT_EQ(t.actions.size() + 1, t.states.size());
}

TEST(Draw, TerrainFieldMarkersAndArrows) {
  const GridWorld w = ToyNavigationWorld();
  engine::DrawList list;
  DrawTerrain(w, 7, &list);
  ASSERT_EQ(list.fields.size(), 1u);
  EXPECT_EQ(list.fields[0].width, 10);
  EXPECT_EQ(list.fields[0].colors.size(), 70u);
  EXPECT_EQ(list.fields[0].version, 7u);
  EXPECT_EQ(list.fields[0].colors[w.StateOf({3, 2})], w.terrains[2].color);  // rocks
  DrawMarkers(w, &list);
  EXPECT_FALSE(list.texts.empty());  // "S"
  const engine::TabularMdp mdp = *BuildMdp(w);
  const auto vi = engine::SolveValueIteration(mdp, engine::LinearReward(mdp, w.true_weights));
  engine::DrawList arrows;
  DrawPolicyArrows(w, vi.greedy, 1, &arrows);
  EXPECT_EQ(arrows.polygons.size(), 69u);  // every cell but the terminal goal
  engine::DrawList sparse;
  DrawPolicyArrows(w, vi.greedy, 3, &sparse);
  EXPECT_LT(sparse.polygons.size(), 20u);
}

TEST(Draw, TerrainBoundariesOutlineTheRocks) {
  engine::DrawList list;
  DrawTerrainBoundaries(ToyNavigationWorld(), &list);
  // the 4 × 4 rock block has 16 edges to grass; the path meets the grass along 9 + 5 edges
  // (plus one more where the path column meets the goal); the goal meets grass once
  EXPECT_GE(list.segments.size(), 16u);
  EngineSegmentsAreUnitLength(list);
}

TEST(Draw, ColorScales) {
  Eigen::VectorXd v(3);
  v << -2, 0, 1;
  const ColorScale div = ColorScale::Fit(v);
  EXPECT_TRUE(div.diverging);
  EXPECT_DOUBLE_EQ(div.lo, -2);
  EXPECT_DOUBLE_EQ(div.hi, 2);
  // zero is near white, the extremes are saturated and distinct
  const uint32_t zero = div.ColorOf(0);
  EXPECT_GT(zero & 0xff, 230u);
  EXPECT_NE(div.ColorOf(-2), div.ColorOf(2));
  v << 1, 2, 3;
  EXPECT_FALSE(ColorScale::Fit(v).diverging);
  EXPECT_EQ(ContrastingText(0xffffffff), engine::PackRgba(0, 0, 0));
  EXPECT_EQ(ContrastingText(0xff000000), engine::PackRgba(255, 255, 255));
}

}  // namespace
}  // namespace apprentice::tasks::gridworld
