#pragma once
// How the gridworld draws itself onto an engine DrawList (STYLE.md §1): terrain, start and goal
// markers, scalar fields (reward, value) with their colour scale, greedy-policy arrows and
// demonstrations. World units are cells: cell (x, y) covers [x, x+1] × [y, y+1], y to the north.
// No GL, no ImGui: the GUI renders the DrawList.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/draw_list.h"
#include "engine/policy.h"
#include "engine/trajectory.h"
#include "tasks/gridworld/gridworld.h"

namespace apprentice::tasks::gridworld {

/// How scalars map to colours: diverging (red < 0 < blue, white at 0, symmetric) when the values
/// straddle zero, sequential (viridis) otherwise. Thread contract: a value.
struct ColorScale {
  double lo = 0.0;
  double hi = 1.0;
  bool diverging = false;

  /// The colour of v (clamped to [lo, hi]), packed 0xAABBGGRR.
  uint32_t ColorOf(double v) const;
  /// A scale spanning `values` (a flat field gets a small range around its value).
  static ColorScale Fit(const Eigen::VectorXd& values, bool allow_diverging = true);
};

/// Black or white, whichever reads better on `background` (0xAABBGGRR).
uint32_t ContrastingText(uint32_t background);

/// The terrain as one cell field (terrain colours), thin cell lines when the grid is small and
/// macro-cell boundaries when the world has them. `version` tags the field for caching.
void DrawTerrain(const GridWorld& world, uint64_t version, engine::DrawList* out);

/// Lines along the edges between cells of different terrain, so the terrain's regions stay
/// visible under a reward or value heatmap.
void DrawTerrainBoundaries(const GridWorld& world, engine::DrawList* out);

/// One colour per cell from `values` (one per state) under `scale`.
void DrawScalarField(const GridWorld& world, const Eigen::VectorXd& values, const ColorScale& scale,
                     uint64_t version, engine::DrawList* out);

/// The numbers of `values` written in the cells (hidden below `min_pixels_per_unit` of zoom);
/// `background` gives the cell colours the text must contrast with (may be empty: dark text).
/// `raise` moves the numbers up within the cell (0: centred; 0.25: upper half, to leave room for arrows).
void DrawCellNumbers(const GridWorld& world, const Eigen::VectorXd& values,
                     const std::vector<uint32_t>& background, float min_pixels_per_unit,
                     engine::DrawList* out, float raise = 0.0f);

/// Start cells (an outlined "S" disc) and the goal (a flag-like star with "G").
void DrawMarkers(const GridWorld& world, engine::DrawList* out);

/// An arrow per cell for a deterministic policy, every `stride` cells in x and y (stride ≥ 1);
/// terminal cells get none; "stay" draws a dot. `compact` draws short arrows in the lower half of
/// each cell, leaving the upper half to numbers.
void DrawPolicyArrows(const GridWorld& world, const engine::Policy& policy, int stride,
                      engine::DrawList* out, bool compact = false);

/// A demonstration as a polyline through cell centres with a start dot and an end arrow head.
void DrawTrajectory(const GridWorld& world, const engine::Trajectory& trajectory, uint32_t color,
                    float width, engine::DrawList* out);

/// A disc marking "the agent is here" (replay, arrow-key driving).
void DrawAgent(const GridWorld& world, Cell cell, uint32_t color, engine::DrawList* out);

/// A translucent outline of a rectangle of cells (editor previews, hover).
void DrawCellRect(Cell a, Cell b, uint32_t color, float width, engine::DrawList* out);

/// The centre of a cell in world units.
engine::Vec2 CellCenter(Cell c);

/// Per-state reward w·φ(s) of `world`'s MDP (state features only); empty when sizes disagree.
Eigen::VectorXd StateRewards(const engine::TabularMdp& mdp, const Eigen::VectorXd& weights);

}  // namespace apprentice::tasks::gridworld
