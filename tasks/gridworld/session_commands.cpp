// GridworldTask: its script commands (none of its own yet: the workbench's general table still
// holds the gridworld's — tool, terrain, weights, overlay, demo, replay) and its part of
// report.json (the world, the document, tools, overlays, weights, plan, demonstrations).

#include <cstdio>

#include "tasks/gridworld/learning.h"
#include "tasks/gridworld/session.h"

namespace apprentice::tasks::gridworld {

using engine::Json;

namespace {

Json CellJson(Cell c) { return Json::array({c.x, c.y}); }

}  // namespace

std::optional<Json> GridworldTask::PathStatesJson(const learners::LearnerRun& run, const learners::LearnedPath& path) const {
  const auto world = GridworldOf(run);
  if (!world) return std::nullopt;
  Json cells = Json::array();
  for (engine::StateId s : path.states) cells.push_back(CellJson(world->CellOf(s)));
  return cells;
}

std::optional<Status> GridworldTask::Command(const std::vector<std::string>&, const CommandPaths&) { return std::nullopt; }

// the report's fields in the order report.json has always had them (the host writes them at its top level)
Json GridworldTask::Report() const {
  const GridWorld& world = doc_.world;
  Json r;
  Json jw;
  jw["name"] = world.name;
  jw["width"] = world.width;
  jw["height"] = world.height;
  char digest[20];
  std::snprintf(digest, sizeof digest, "%016llx", static_cast<unsigned long long>(Digest(world)));
  jw["digest"] = digest;
  jw["goal"] = world.goal ? CellJson(*world.goal) : Json();
  Json starts = Json::array();
  for (const Cell& c : world.starts) starts.push_back(CellJson(c));
  jw["starts"] = starts;
  Json counts = Json::object();
  for (size_t t = 0; t < world.terrains.size(); ++t) {
    int n = 0;
    for (int s = 0; s < world.NumCells(); ++s) n += world.TerrainAt(world.CellOf(s)) == static_cast<int>(t);
    counts[world.terrains[t].name] = n;
  }
  jw["terrain_counts"] = counts;
  r["world"] = jw;
  r["path"] = path_;
  r["dirty"] = Dirty();
  r["undo_depth"] = history_.UndoDepth();
  r["redo_depth"] = history_.RedoDepth();
  r["tool"] = ToolName(tool_);
  r["overlays"] = {{"fill", FillName(overlays_.fill)}, {"arrows", overlays_.arrows},
                   {"demos", overlays_.demos}, {"numbers", overlays_.numbers},
                   {"rollouts", overlays_.rollouts}};
  Json weights;
  weights["features"] = feature_names();
  weights["what_if"] = std::vector<double>(weights_.data(), weights_.data() + weights_.size());
  if (HasTrueWeights())
    weights["true"] = std::vector<double>(world.true_weights.data(), world.true_weights.data() + world.true_weights.size());
  r["weights"] = weights;
  if (const auto& plan = plan_) {
    Json p;
    p["current"] = !PlanPending();
    p["sweeps"] = plan->sweeps;
    p["converged"] = plan->converged;
    p["millis"] = plan->millis;
    const Cell start = DefaultStart(world);
    if (plan->values.size() == world.NumCells()) {
      p["start"] = CellJson(start);
      p["value_at_start"] = plan->values[world.StateOf(start)];
      p["greedy_at_start"] = ActionNames()[plan->greedy.Action(world.StateOf(start))];
      const engine::Trajectory greedy = GreedyPath(world, plan->greedy, start, 2 * (world.width + world.height));
      Json path = Json::array();
      for (engine::StateId s : greedy.states) path.push_back(CellJson(world.CellOf(s)));
      p["greedy_path"] = path;
      p["value_min"] = plan->values.minCoeff();
      p["value_max"] = plan->values.maxCoeff();
    }
    r["plan"] = p;
  }
  Json demos = Json::array();
  for (const auto& t : doc_.demos.trajectories) {
    Json cells = Json::array(), actions = Json::array();
    for (engine::StateId s : t.states) cells.push_back(CellJson(world.CellOf(s)));
    for (int a : t.actions) actions.push_back(ActionNames()[a]);
    demos.push_back({{"length", t.states.size()}, {"cells", cells}, {"actions", actions}});
  }
  r["demonstrations"] = demos;
  r["selected_demonstration"] = selected_demo_ + 1;
  Json recording = Json::array();
  for (const Cell& c : recorder_.Cells()) recording.push_back(CellJson(c));
  r["recording"] = recording;
  return r;
}

}  // namespace apprentice::tasks::gridworld
