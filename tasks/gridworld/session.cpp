// GridworldTask: the document, its files and presets, undo, and the MDP built from the world.

#include "tasks/gridworld/session.h"

#include <algorithm>
#include <filesystem>
#include <map>

namespace apprentice::tasks::gridworld {

using engine::PackRgba;

namespace {

GridWorld EmptyWorld() {
  GridWorld w;
  w.name = "untitled";
  w.description = "An empty world to paint";
  w.width = 12;
  w.height = 8;
  w.gamma = 0.95;
  w.terrains = {{"ground", PackRgba(215, 190, 140)},
                {"grass", PackRgba(106, 174, 95)},
                {"water", PackRgba(80, 140, 220)},
                {"rocks", PackRgba(107, 88, 80)}};
  w.terrain.assign(w.NumCells(), 0);
  w.goal = Cell{11, 7};
  w.starts = {{0, 0}};
  w.true_weights = Eigen::VectorXd::Zero(0);
  return w;
}

std::string SiblingDemosPath(const std::string& scenario_path) {
  std::filesystem::path p(scenario_path);
  p.replace_extension();
  return p.string() + ".demos.json";
}

}  // namespace

const char* ToolName(Tool tool) {
  switch (tool) {
    case Tool::kPan: return "pan";
    case Tool::kBrush: return "brush";
    case Tool::kRect: return "rect";
    case Tool::kFill: return "fill";
    case Tool::kStart: return "start";
    case Tool::kGoal: return "goal";
    case Tool::kDemo: return "demo";
  }
  return "?";
}

std::optional<Tool> ParseTool(const std::string& name) {
  for (Tool t : {Tool::kPan, Tool::kBrush, Tool::kRect, Tool::kFill, Tool::kStart, Tool::kGoal, Tool::kDemo})
    if (name == ToolName(t)) return t;
  if (name == "rectangle") return Tool::kRect;
  if (name == "demonstrate") return Tool::kDemo;
  return std::nullopt;
}

const char* FillName(CellFill fill) {
  switch (fill) {
    case CellFill::kTerrain: return "terrain";
    case CellFill::kReward: return "reward";
    case CellFill::kValue: return "value";
  }
  return "?";
}

GridworldTask::GridworldTask() { (void)OpenPreset("toy-navigation"); }

GridworldTask::~GridworldTask() = default;

std::unique_ptr<Task> MakeGridworldTask() { return std::make_unique<GridworldTask>(); }

void GridworldTask::Say(std::string text, bool error) {
  last_message_ = text;
  if (host().say) host().say(text, error);
}

std::vector<TaskPreset> GridworldTask::Presets() const {
  return {{"toy-navigation", "Toy navigation (lecture, 10×7)"},
          {"abbeel-ng-32", "Abbeel & Ng 32×32 (macro-cells 4×4)"},
          {"abbeel-ng-128", "Abbeel & Ng 128×128 (macro-cells 16×16)"},
          {"empty", "Empty 12×8 world to paint"}};
}

void GridworldTask::Reset(Document doc, std::string path) {
  doc_ = std::move(doc);
  path_ = std::move(path);
  history_.Clear();
  saved_revision_ = history_.Revision();
  recorder_.Clear();
  selected_demo_ = doc_.demos.trajectories.empty() ? -1 : 0;
  playing_ = false;
  timeline_ = 0;
  brush_terrain_ = std::min<int>(brush_terrain_, static_cast<int>(doc_.world.terrains.size()) - 1);
  mdp_digest_ = 0;
  weights_.resize(0);
  DocumentChanged();
  ApplyTrueWeights();  // a new document: not a hand-set weight, so the scene keeps following the learner
}

Status GridworldTask::OpenPreset(const std::string& id) {
  GridWorld world;
  if (id == "toy-navigation")
    world = ToyNavigationWorld();
  else if (id == "abbeel-ng-32")
    world = AbbeelNgWorld(1, 32, 4);
  else if (id == "abbeel-ng-128")
    world = AbbeelNgWorld(1, 128, 16);
  else if (id == "empty")
    world = EmptyWorld();
  else
    return Error{"unknown preset \"" + id + "\" (toy-navigation, abbeel-ng-32, abbeel-ng-128, empty)"};
  Reset({std::move(world), {}}, "");
  demos_path_.clear();
  Say("opened preset " + id);
  return Status::Ok();
}

void GridworldTask::OpenRecovered(Document doc, std::string path) {
  Reset(std::move(doc), std::move(path));
  saved_revision_ = -1;  // recovered work is unsaved until the user saves it
  demos_path_.clear();
  Say("recovered unsaved work" + (path_.empty() ? std::string() : " of " + path_) + ": save it to keep it");
}

Status GridworldTask::WriteRecoveryCopy(const std::string& world_path, const std::string& demos_path) const {
  if (Status s = SaveScenario(world_path, doc_.world); !s) return s;
  DemonstrationSet demos = doc_.demos;
  demos.scenario_digest = Digest(doc_.world);
  return gridworld::SaveDemonstrations(demos_path, doc_.world, demos);
}

Status GridworldTask::OpenRecovered(const std::string& world_path, const std::string& demos_path,
                                    const std::string& original_path) {
  Result<GridWorld> world = LoadScenario(world_path);
  if (!world) return world.error();
  Document doc{std::move(*world), {}};
  Result<DemonstrationSet> demos = LoadDemonstrations(demos_path, doc.world);
  if (!demos) return demos.error();
  doc.demos = std::move(*demos);
  OpenRecovered(std::move(doc), original_path);
  return Status::Ok();
}

std::string GridworldTask::Summary() const {
  return doc_.world.name + " · " + std::to_string(doc_.demos.trajectories.size()) + " demonstration(s)";
}

Status GridworldTask::Open(const std::string& path) {
  Result<GridWorld> world = LoadScenario(path);
  if (!world) return world.error();
  Document doc{std::move(*world), {}};
  std::string note;
  const std::string sibling = SiblingDemosPath(path);
  demos_path_.clear();
  if (std::filesystem::exists(sibling)) {
    std::string warning;
    Result<DemonstrationSet> demos = LoadDemonstrations(sibling, doc.world, &warning);
    if (demos) {
      doc.demos = std::move(*demos);
      demos_path_ = sibling;
      note = " with " + std::to_string(doc.demos.trajectories.size()) + " demonstration(s)";
    } else {
      note = " (its demonstrations were not loaded: " + demos.error().message + ")";
    }
  }
  Reset(std::move(doc), path);
  Say("opened " + path + note);
  return Status::Ok();
}

Status GridworldTask::Save(const std::string& path) {
  if (Status s = doc_.world.Validate(); !s) return Error{"not saved: " + s.error().message};
  if (Status s = SaveScenario(path, doc_.world); !s) return s;
  std::string note;
  const std::string sibling = SiblingDemosPath(path);
  if (!doc_.demos.trajectories.empty()) {
    DemonstrationSet demos = doc_.demos;
    demos.scenario_digest = Digest(doc_.world);
    if (Status s = gridworld::SaveDemonstrations(sibling, doc_.world, demos); !s)
      return Error{"saved " + path + " but not its demonstrations: " + s.error().message};
    demos_path_ = sibling;
    note = " and " + sibling;
  }
  path_ = path;
  saved_revision_ = history_.Revision();
  Say("saved " + path + note);
  return Status::Ok();
}

Status GridworldTask::OpenDemonstrations(const std::string& path) {
  std::string warning;
  Result<DemonstrationSet> demos = LoadDemonstrations(path, doc_.world, &warning);
  if (!demos) return demos.error();
  Edit("open demonstrations", [&](Document& d) { d.demos = std::move(*demos); });
  demos_path_ = path;
  selected_demo_ = doc_.demos.trajectories.empty() ? -1 : 0;
  Say("opened " + path + (warning.empty() ? "" : " (warning: " + warning + ")"), !warning.empty());
  return Status::Ok();
}

Status GridworldTask::SaveDemonstrations(const std::string& path) {
  DemonstrationSet demos = doc_.demos;
  demos.scenario_digest = Digest(doc_.world);
  if (Status s = gridworld::SaveDemonstrations(path, doc_.world, demos); !s) return s;
  demos_path_ = path;
  Say("saved " + std::to_string(demos.trajectories.size()) + " demonstration(s) to " + path);
  return Status::Ok();
}

bool GridworldTask::Commit(const std::string& label, Document before) {
  if (SameDocument(before, doc_)) return false;
  history_.Push({label, std::move(before), doc_});
  DocumentChanged();
  return true;
}

bool GridworldTask::Undo() {
  const std::string label = history_.UndoLabel();
  if (!history_.Undo(&doc_)) return false;
  DocumentChanged();
  Say("undid " + label);
  return true;
}

bool GridworldTask::Redo() {
  const std::string label = history_.RedoLabel();
  if (!history_.Redo(&doc_)) return false;
  DocumentChanged();
  Say("redid " + label);
  return true;
}

Status GridworldTask::Resize(int width, int height) {
  Document before = doc_;
  if (Status s = gridworld::Resize(&doc_, width, height); !s) return s;
  Commit("resize to " + std::to_string(width) + "×" + std::to_string(height), std::move(before));
  recorder_.Clear();
  return Status::Ok();
}

void GridworldTask::DocumentChanged() {
  ++document_version_;
  const int n = static_cast<int>(doc_.demos.trajectories.size());
  if (selected_demo_ >= n) selected_demo_ = n - 1;
  if (brush_terrain_ >= static_cast<int>(doc_.world.terrains.size())) brush_terrain_ = 0;
  // a recorded path that no longer fits the world is dropped
  for (const Cell& c : recorder_.Cells())
    if (!doc_.world.Contains(c)) {
      recorder_.Clear();
      break;
    }
  if (Digest(doc_.world) != mdp_digest_) RebuildMdp();
  if (host().document_changed) host().document_changed();
}

void GridworldTask::RebuildMdp() {
  mdp_digest_ = Digest(doc_.world);
  const std::vector<std::string> old_names = feature_names();
  const Eigen::VectorXd old_weights = weights_;
  Result<engine::TabularMdp> mdp = BuildMdp(doc_.world);
  if (!mdp) {
    mdp_.reset();
    Say("the world has no valid MDP: " + mdp.error().message, true);
    return;
  }
  mdp_ = std::make_shared<const engine::TabularMdp>(std::move(*mdp));
  if (mdp_->feature_names != old_names) {
    // keep the weights of features that survive, by name; new ones start at their true value or 0
    std::map<std::string, double> by_name;
    for (size_t i = 0; i < old_names.size() && static_cast<int>(i) < old_weights.size(); ++i)
      by_name[old_names[i]] = old_weights[i];
    weights_ = Eigen::VectorXd::Zero(mdp_->num_features());
    for (int i = 0; i < weights_.size(); ++i) {
      auto it = by_name.find(mdp_->feature_names[i]);
      if (it != by_name.end())
        weights_[i] = it->second;
      else if (HasTrueWeights())
        weights_[i] = doc_.world.true_weights[i];
    }
  }
  RequestPlan();
}

}  // namespace apprentice::tasks::gridworld
