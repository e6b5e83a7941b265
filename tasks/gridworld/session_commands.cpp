// GridworldTask: its script commands as a table (tool, terrain, weights, weight, overlay, demo,
// replay, timeline: docs/workbench.md's "Script format" lists them with the general ones; the
// script runs one frame after each), its `expect` values and its part of report.json (the world,
// the document, tools, overlays, weights, plan, demonstrations).

#include <Eigen/Core>
#include <cstdio>
#include <functional>
#include <memory>

#include "tasks/gridworld/learning.h"
#include "tasks/gridworld/session.h"

namespace apprentice::tasks::gridworld {

using engine::Json;
using tasks::ArgSpec;
using tasks::CommandArgs;
using tasks::CommandSpec;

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

CommandTable GridworldCommandTable(GridworldTask* g) {
  CommandTable t;
  auto then_frame = [](auto handler) { return handler; };  // the script runs a frame after each task command
  auto add = [&t](std::string name, std::vector<ArgSpec> args, std::string help, std::function<Status(const CommandArgs&)> handler) {
    t.Add(CommandSpec{std::move(name), std::move(args), std::move(help), std::move(handler)});
  };
  add("tool", {ArgSpec::Choice("NAME", {"demo", "brush", "rect", "fill", "start", "goal", "pan", "rectangle", "demonstrate"})},
      "choose the editing tool", then_frame([g](const CommandArgs& a) -> Status {
        g->SetTool(*ParseTool(a.Word("NAME")));
        return Status::Ok();
      }));
  add("terrain", {ArgSpec::Word("N|NAME")}, "the terrain to paint (numbers from 1, or its name)",
      then_frame([g](const CommandArgs& a) -> Status {
        const std::string& w = a.Word("N|NAME");
        const auto& terrains = g->world().terrains;
        for (size_t i = 0; i < terrains.size(); ++i)
          if (terrains[i].name == w) return g->SetBrushTerrain(static_cast<int>(i)), Status::Ok();
        Result<tasks::ArgValue> n = tasks::ParseArg(ArgSpec::Int("N", 1, static_cast<int>(terrains.size())), w);
        if (!n) return Error{"no terrain \"" + w + "\" (1.." + std::to_string(terrains.size()) + " or a name)"};
        g->SetBrushTerrain(n->integer - 1);
        return Status::Ok();
      }));
  add("weights true", {}, "set every what-if weight to the true weights (re-plans)",
      then_frame([g](const CommandArgs&) { return g->ResetWeights(), Status::Ok(); }));
  add("weights zeros", {}, "set every what-if weight to 0",
      then_frame([g](const CommandArgs&) { return g->SetWeights(Eigen::VectorXd::Zero(g->weights().size())); }));
  add("weights", {ArgSpec::Rest("W")}, "set the what-if weights W1 W2 … (one per feature)",
      then_frame([g](const CommandArgs& a) -> Status {
        const std::vector<std::string>& words = a.Rest("W");
        Eigen::VectorXd v(static_cast<int>(words.size()));
        for (size_t i = 0; i < words.size(); ++i) {
          Result<tasks::ArgValue> x = a.Parse(ArgSpec::Number("W"), words[i]);
          if (!x) return x.error();
          v[static_cast<int>(i)] = x->number;
        }
        return g->SetWeights(v);
      }));
  add("weight", {ArgSpec::Word("FEATURE"), ArgSpec::Number("VALUE")}, "set one what-if weight (terrain:rocks or rocks)",
      then_frame([g](const CommandArgs& a) { return g->SetWeight(a.Word("FEATURE"), a.Number("VALUE")); }));

  add("overlay", {ArgSpec::Choice("FILL", {"terrain", "reward", "heatmap", "value"})}, "what colours the cells",
      then_frame([g](const CommandArgs& a) -> Status {
        const std::string& f = a.Word("FILL");
        g->overlays().fill = f == "terrain" ? CellFill::kTerrain : f == "value" ? CellFill::kValue : CellFill::kReward;
        return Status::Ok();
      }));
  struct Layer {
    const char* name;
    bool Overlays::*member;
    const char* help;
  };
  for (const Layer& layer : {Layer{"arrows", &Overlays::arrows, "the greedy policy's arrows"},
                             Layer{"demos", &Overlays::demos, "the demonstrations"},
                             Layer{"numbers", &Overlays::numbers, "numbers in the cells"},
                             Layer{"rollouts", &Overlays::rollouts, "Compare's learned paths in the scene (on by default)"}}) {
    add(std::string("overlay ") + layer.name, {ArgSpec::OnOff()}, std::string("show or hide ") + layer.help,
        then_frame([g, member = layer.member](const CommandArgs& a) {
          g->overlays().*member = a.On("on|off");
          return Status::Ok();
        }));
  }
  add("demo finish", {}, "finish the path being laid", then_frame([g](const CommandArgs&) -> Status {
        if (!g->FinishDemo()) return Error{g->last_message()};
        return Status::Ok();
      }));
  add("demo cancel", {}, "cancel the path being laid", then_frame([g](const CommandArgs&) { return g->CancelDemo(), Status::Ok(); }));
  add("demo expert", {}, "add the expert's demonstration", then_frame([g](const CommandArgs&) { return g->AddExpertDemo(); }));
  for (const char* name : {"select", "delete"}) {
    const bool select = name == std::string("select");
    add(std::string("demo ") + name, {ArgSpec::Int("I")},
        select ? "select demonstration I (from 1)" : "delete demonstration I (from 1)",
        then_frame([g, select](const CommandArgs& a) -> Status {
          const int n = static_cast<int>(g->doc().demos.trajectories.size());
          const int i = a.Int("I");
          if (i < 1 || i > n) return Error{"no demonstration " + a.Word("I") + " (1.." + std::to_string(n) + ")"};
          if (select) g->SelectDemo(i - 1);
          else g->DeleteDemo(i - 1);
          return Status::Ok();
        }));
  }
  add("replay", {ArgSpec::Choice("STATE", {"play", "pause"})}, "play or pause the selected demonstration",
      then_frame([g](const CommandArgs& a) -> Status {
        const bool play = a.Word("STATE") == "play";
        if (play && g->selected_demo() < 0) return Error{"no demonstration is selected"};
        g->SetPlaying(play);
        return Status::Ok();
      }));
  add("timeline", {ArgSpec::Number("STEP")}, "set the replay's position", then_frame([g](const CommandArgs& a) -> Status {
        if (g->selected_demo() < 0) return Error{"no demonstration is selected"};
        g->SetPlaying(false);
        g->SetTimeline(static_cast<float>(a.Number("STEP")));
        return Status::Ok();
      }));

  return t;
}

std::optional<Status> GridworldTask::Command(const std::vector<std::string>& words, const CommandPaths& paths) {
  if (!commands_) commands_ = std::make_unique<CommandTable>(GridworldCommandTable(this));
  // `overlay path on|off` is the workbench's (the learned path of any task)
  if (words.size() >= 2 && words[0] == "overlay" && words[1] == "path") return std::nullopt;
  if (!commands_->Find(words)) return std::nullopt;
  return commands_->Dispatch(words, paths);
}

const CommandTable* GridworldTask::Commands() const {
  if (!commands_) commands_ = std::make_unique<CommandTable>(GridworldCommandTable(const_cast<GridworldTask*>(this)));
  return commands_.get();
}

std::optional<std::string> GridworldTask::ExpectValue(const std::string& what) const {
  if (what == "demos") return std::to_string(doc_.demos.trajectories.size());
  if (what == "undo") return std::to_string(history_.UndoDepth());
  if (what == "tool") return ToolName(tool_);
  if (what == "fill") return FillName(overlays_.fill);
  if (what == "recording") return std::to_string(recorder_.Cells().size());
  return std::nullopt;
}

void GridworldTask::BenchReplanStep(int frame) {
  if (weights_.size() > 0) SetWeightAt(0, weights_[0] + ((frame % 2) ? 0.01 : -0.01));
}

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
