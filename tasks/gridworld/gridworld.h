#pragma once
// The gridworld task's model: what the editor edits, what a scenario file holds, and how it
// becomes a TabularMdp. It needs nothing beyond engine/.
//
// Cells (x, y) with x = 0..W−1 to the east and y = 0..H−1 to the north; state s = x + W·y.
// Actions 0 east (+x), 1 north (+y), 2 west (−x), 3 south (−y), and 4 stay when there are five.
// With probability `slip` the chosen action is replaced by one drawn uniformly from all actions
// (so the intended move happens with probability 1 − slip + slip/A, as in bench/ref_irl.py); a
// move off the grid leaves the agent where it is.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/json_io.h"
#include "engine/mdp.h"
#include "engine/result.h"
#include "engine/trajectory.h"

namespace apprentice::tasks::gridworld {

using engine::StateId;

struct Cell {
  int x = 0;
  int y = 0;
  bool operator==(const Cell&) const = default;
};

/// A kind of ground; each one is a feature "terrain:<name>" when terrain features are on.
struct TerrainType {
  std::string name;
  uint32_t color = 0xff808080;  ///< 0xAABBGGRR, as Dear ImGui packs colours
};

/// The editable world. Thread contract: a value.
/// A scenario holds at most this many cells (2²⁰: docs/file-formats.md, Limits); a square world at
/// most kMaxSquareSide a side.
inline constexpr int64_t kMaxCells = int64_t{1} << 20;
inline constexpr int kMaxSquareSide = 1024;

struct GridWorld {
  std::string name = "untitled";
  std::string description;
  int width = 8;
  int height = 8;
  int num_actions = 4;  ///< 4 (compass moves) or 5 (plus stay)
  double slip = 0.0;
  double gamma = 0.99;
  std::vector<TerrainType> terrains{{"ground", 0xff9bc4a0}};
  std::vector<uint8_t> terrain;  ///< width·height terrain ids; empty means all 0
  bool terrain_features = true;  ///< one-hot terrain indicators
  int macro_cell = 0;            ///< > 0: indicators of macro_cell × macro_cell blocks
  std::optional<Cell> goal;      ///< the goal cell, terminal when goal_terminal
  bool goal_terminal = true;
  std::vector<Cell> starts;      ///< start cells, drawn uniformly; empty: every cell
  Eigen::VectorXd true_weights;  ///< over the features; empty when unknown

  int NumCells() const { return width * height; }
  StateId StateOf(Cell c) const { return c.x + width * c.y; }
  Cell CellOf(StateId s) const { return {s % width, s / width}; }
  bool Contains(Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < width && c.y < height; }
  int TerrainAt(Cell c) const { return terrain.empty() ? 0 : terrain[StateOf(c)]; }
  int MacroColumns() const { return macro_cell > 0 ? (width + macro_cell - 1) / macro_cell : 0; }
  int MacroRows() const { return macro_cell > 0 ? (height + macro_cell - 1) / macro_cell : 0; }
  int NumFeatures() const;
  std::vector<std::string> FeatureNames() const;
  /// The cell one move away (off-grid moves stay put).
  Cell Move(Cell c, int action) const;

  /// Sizes, ids, probabilities, cells and weights; the message says what is wrong.
  Status Validate() const;
};

/// Names of the actions, in id order ("east", "north", "west", "south", "stay").
const std::vector<std::string>& ActionNames();

/// The MDP of a valid world (features, start distribution, terminal goal).
Result<engine::TabularMdp> BuildMdp(const GridWorld& world);

/// Abbeel & Ng 2004 §4.1: size × size cells in macro-cells of macro × macro, 30 % random moves,
/// γ = 0.99, features = macro-cell indicators, uniform starts, no goal; true weight of each
/// macro-cell 0 with probability 0.9, else Uniform[0, 1], normalised to ‖w*‖₁ = 1 (redrawn if
/// all are zero). Seeded: the same seed gives the same world on every build.
GridWorld AbbeelNgWorld(uint64_t seed, int size = 128, int macro = 16, double slip = 0.3,
                        double gamma = 0.99);

/// The lecture's toy navigation world: paths and grass cost −1, rocks −10, the goal +10.
GridWorld ToyNavigationWorld();

/// A 64-bit digest of everything that defines the MDP (not the name or description).
uint64_t Digest(const GridWorld& world);

// ---- files (formats documented in docs/file-formats.md) ----

engine::Json ScenarioToJson(const GridWorld& world);
/// Reads the "world" part of a scenario; throws engine::JsonFormatError (use LoadScenario).
GridWorld ScenarioFromJson(const engine::JsonCursor& root);
Status SaveScenario(const std::string& path, const GridWorld& world);
Result<GridWorld> LoadScenario(const std::string& path);

/// Demonstrations recorded in `world`: cells as [x, y], actions by name.
struct DemonstrationSet {
  std::string source = "unknown";  ///< "expert", "human", ...
  uint64_t scenario_digest = 0;
  std::vector<engine::Trajectory> trajectories;
};
engine::Json DemonstrationsToJson(const GridWorld& world, const DemonstrationSet& demos);
Status SaveDemonstrations(const std::string& path, const GridWorld& world,
                          const DemonstrationSet& demos);
/// Every cell must lie in `world` and every action be one of its actions; consecutive cells must
/// be reachable in one move. A digest from another world is reported in `*warning`.
Result<DemonstrationSet> LoadDemonstrations(const std::string& path, const GridWorld& world,
                                            std::string* warning = nullptr);

}  // namespace apprentice::tasks::gridworld
