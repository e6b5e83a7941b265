// The gridworld task's generic edits (Task::EditKinds / ApplyEdit, what the conformance suite and
// fuzzers drive) and its imitation capabilities: the world simulated as an Environment, the
// value-iteration Expert under its true weights, and the arrow keys as HumanControl
// (tasks/gridworld/environment.h; docs/imitation-capabilities.md).

#include "tasks/gridworld/session.h"

#include "engine/rng.h"
#include "tasks/gridworld/environment.h"

namespace apprentice::tasks::gridworld {

std::vector<std::string> GridworldTask::EditKinds() const {
  return {"paint-cell", "move-goal", "add-expert-demonstration", "delete-demonstration"};
}

Status GridworldTask::ApplyEdit(const std::string& kind, uint64_t seed) {
  const GridWorld& w = doc_.world;
  if (w.width <= 0 || w.height <= 0) return Error{"gridworld: the world has no cells"};
  engine::Rng rng(seed);
  const Cell cell{static_cast<int>(rng.UniformInt(w.width)), static_cast<int>(rng.UniformInt(w.height))};
  if (kind == "paint-cell") {
    const int terrains = static_cast<int>(w.terrains.size());
    if (terrains < 2) return Error{"gridworld: paint-cell needs two terrains"};
    // another terrain than the cell has now, so the edit always changes the document
    const int next = (w.TerrainAt(cell) + 1 + static_cast<int>(rng.UniformInt(terrains - 1))) % terrains;
    Edit("paint", [&](Document& d) {
      if (d.world.terrain.empty()) d.world.terrain.assign(static_cast<size_t>(d.world.NumCells()), 0);
      d.world.terrain[static_cast<size_t>(d.world.StateOf(cell))] = static_cast<uint8_t>(next);
    });
    return Status::Ok();
  }
  if (kind == "move-goal") {
    if (w.goal && *w.goal == cell) return Error{"gridworld: the goal is already at (" + std::to_string(cell.x) + ", " + std::to_string(cell.y) + ")"};
    Edit("move the goal", [&](Document& d) { d.world.goal = cell; });
    return Status::Ok();
  }
  if (kind == "add-expert-demonstration") return AddExpertDemo();
  if (kind == "delete-demonstration") {
    if (doc_.demos.trajectories.empty()) return Error{"gridworld: no demonstration to delete"};
    if (!DeleteDemo(static_cast<int>(rng.UniformInt(static_cast<int>(doc_.demos.trajectories.size())))))
      return Error{"gridworld: the demonstration could not be deleted"};
    return Status::Ok();
  }
  return Error{"gridworld: no edit \"" + kind + "\" (paint-cell, move-goal, add-expert-demonstration, delete-demonstration)"};
}

std::unique_ptr<imitation::Environment> GridworldTask::MakeEnvironment() const {
  Result<std::unique_ptr<GridEnvironment>> env = GridEnvironment::Make(doc_.world);
  if (!env) return nullptr;
  return std::move(*env);
}

std::unique_ptr<imitation::Expert> GridworldTask::MakeExpert() const {
  Result<std::unique_ptr<GridExpert>> expert = GridExpert::Make(doc_.world);
  if (!expert) return nullptr;  // a world without true weights has no supervisor
  return std::move(*expert);
}

const imitation::HumanControl* GridworldTask::Human() const {
  static const GridHumanControl kKeys;
  return &kKeys;
}

}  // namespace apprentice::tasks::gridworld
