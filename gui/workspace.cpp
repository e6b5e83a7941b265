#include "gui/workspace.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "engine/learners/results_io.h"
#include "engine/solvers.h"

namespace apprentice::gui {

using engine::PackRgba;

namespace {

constexpr uint32_t kDemoPalette[] = {PackRgba(0, 114, 178), PackRgba(230, 159, 0), PackRgba(0, 158, 115),
                                     PackRgba(86, 180, 233), PackRgba(213, 94, 0), PackRgba(204, 121, 167)};
constexpr uint32_t kSelectedDemo = PackRgba(200, 0, 160);
constexpr uint32_t kRecording = PackRgba(20, 20, 20);
constexpr uint32_t kWhite = PackRgba(255, 255, 255);

gw::GridWorld EmptyWorld() {
  gw::GridWorld w;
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
  w.goal = gw::Cell{11, 7};
  w.starts = {{0, 0}};
  w.true_weights = Eigen::VectorXd::Zero(0);
  return w;
}

std::string SiblingDemosPath(const std::string& scenario_path) {
  std::filesystem::path p(scenario_path);
  p.replace_extension();
  return p.string() + ".demos.json";
}

std::string StripPrefix(const std::string& name) {
  const auto colon = name.find(':');
  return colon == std::string::npos ? name : name.substr(colon + 1);
}

}  // namespace

uint32_t DemoColor(int index, bool selected) { return selected ? kSelectedDemo : kDemoPalette[index % 6]; }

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

const std::vector<Preset>& Presets() {
  static const std::vector<Preset> presets{{"toy-navigation", "Toy navigation (lecture, 10×7)"},
                                           {"abbeel-ng-32", "Abbeel & Ng 32×32 (macro-cells 4×4)"},
                                           {"abbeel-ng-128", "Abbeel & Ng 128×128 (macro-cells 16×16)"},
                                           {"empty", "Empty 12×8 world to paint"}};
  return presets;
}

Workspace::Workspace() { (void)OpenPreset("toy-navigation"); }

void Workspace::Reset(gw::Document doc, std::string path) {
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
  RequestFit();
}

Workspace::~Workspace() = default;

void Workspace::SetTask(std::unique_ptr<Task> session) {
  learning_.Reset();
  task_ = std::move(session);
  task_version_ = task_ ? task_->DocumentVersion() : 0;
  learning_.SetCatalog(task_ ? task_->Learners() : std::vector<learners::LearnerInfo>{});
  applied_record_.reset();
  RequestFit();
  // a session reports its own state in the status bar; an old message would outlive its meaning
  if (task_) message_ = {};
  else Say("back to the gridworld · " + DocumentName());
}

std::vector<Preset> Workspace::TaskPresets() const {
  if (!task_) return Presets();
  std::vector<Preset> out;
  for (const TaskPreset& p : task_->Presets()) out.push_back({p.id, p.label});
  return out;
}

RunBuilder Workspace::Builder() {
  if (task_) {
    Task* session = task_.get();
    return [session](const learners::LearnerInfo& info, const learners::ParamValues& params) {
      return session->BuildRun(info, params);
    };
  }
  return [this](const learners::LearnerInfo& info, const learners::ParamValues& params) -> Result<BuiltRun> {
    Result<std::unique_ptr<LearnerRun>> run = BuildGridworldRun(doc_, mdp_, info.id, params, document_version_);
    if (!run) return run.error();
    Result<std::unique_ptr<learners::Learner>> learner = BuildRegistryLearner(**run);
    if (!learner) return learner.error();
    return BuiltRun{std::move(*run), std::move(*learner)};
  };
}

Status Workspace::OpenPreset(const std::string& id) {
  if (task_) {
    if (Status s = task_->OpenPreset(id); !s) return s;
    RequestFit();
    return Status::Ok();
  }
  gw::GridWorld world;
  if (id == "toy-navigation")
    world = gw::ToyNavigationWorld();
  else if (id == "abbeel-ng-32")
    world = gw::AbbeelNgWorld(1, 32, 4);
  else if (id == "abbeel-ng-128")
    world = gw::AbbeelNgWorld(1, 128, 16);
  else if (id == "empty")
    world = EmptyWorld();
  else
    return Error{"unknown preset \"" + id + "\" (toy-navigation, abbeel-ng-32, abbeel-ng-128, empty)"};
  Reset({std::move(world), {}}, "");
  demos_path_.clear();
  Say("opened preset " + id);
  return Status::Ok();
}

void Workspace::OpenRecovered(gw::Document doc, std::string path) {
  Reset(std::move(doc), std::move(path));
  saved_revision_ = -1;  // recovered work is unsaved until the user saves it
  demos_path_.clear();
  Say("recovered unsaved work" + (path_.empty() ? std::string() : " of " + path_) + ": save it to keep it");
}

Status Workspace::OpenScenario(const std::string& path) {
  if (task_) {
    if (Status s = task_->Open(path); !s) return s;
    RememberRecent(path);
    RequestFit();
    return Status::Ok();
  }
  Result<gw::GridWorld> world = gw::LoadScenario(path);
  if (!world) return world.error();
  gw::Document doc{std::move(*world), {}};
  std::string note;
  const std::string sibling = SiblingDemosPath(path);
  demos_path_.clear();
  if (std::filesystem::exists(sibling)) {
    std::string warning;
    Result<gw::DemonstrationSet> demos = gw::LoadDemonstrations(sibling, doc.world, &warning);
    if (demos) {
      doc.demos = std::move(*demos);
      demos_path_ = sibling;
      note = " with " + std::to_string(doc.demos.trajectories.size()) + " demonstration(s)";
    } else {
      note = " (its demonstrations were not loaded: " + demos.error().message + ")";
    }
  }
  Reset(std::move(doc), path);
  RememberRecent(path);
  Say("opened " + path + note);
  return Status::Ok();
}

Status Workspace::SaveScenario(const std::string& path) {
  if (task_) {
    if (Status s = task_->Save(path); !s) return s;
    RememberRecent(path);
    return Status::Ok();
  }
  if (Status s = doc_.world.Validate(); !s) return Error{"not saved: " + s.error().message};
  if (Status s = gw::SaveScenario(path, doc_.world); !s) return s;
  std::string note;
  const std::string sibling = SiblingDemosPath(path);
  if (!doc_.demos.trajectories.empty()) {
    gw::DemonstrationSet demos = doc_.demos;
    demos.scenario_digest = gw::Digest(doc_.world);
    if (Status s = gw::SaveDemonstrations(sibling, doc_.world, demos); !s)
      return Error{"saved " + path + " but not its demonstrations: " + s.error().message};
    demos_path_ = sibling;
    note = " and " + sibling;
  }
  path_ = path;
  saved_revision_ = history_.Revision();
  RememberRecent(path);
  Say("saved " + path + note);
  return Status::Ok();
}

Status Workspace::OpenDemonstrations(const std::string& path) {
  if (task_) return task_->OpenDemonstrations(path);
  std::string warning;
  Result<gw::DemonstrationSet> demos = gw::LoadDemonstrations(path, doc_.world, &warning);
  if (!demos) return demos.error();
  Edit("open demonstrations", [&](gw::Document& d) { d.demos = std::move(*demos); });
  demos_path_ = path;
  selected_demo_ = doc_.demos.trajectories.empty() ? -1 : 0;
  Say("opened " + path + (warning.empty() ? "" : " (warning: " + warning + ")"), !warning.empty());
  return Status::Ok();
}

Status Workspace::SaveDemonstrations(const std::string& path) {
  if (task_) return task_->SaveDemonstrations(path);
  gw::DemonstrationSet demos = doc_.demos;
  demos.scenario_digest = gw::Digest(doc_.world);
  if (Status s = gw::SaveDemonstrations(path, doc_.world, demos); !s) return s;
  demos_path_ = path;
  Say("saved " + std::to_string(demos.trajectories.size()) + " demonstration(s) to " + path);
  return Status::Ok();
}

void Workspace::RememberRecent(const std::string& path) {
  std::error_code ec;
  const std::string abs = std::filesystem::absolute(path, ec).lexically_normal().string();
  std::erase(recent_, abs);
  recent_.push_front(abs);
  while (recent_.size() > 8) recent_.pop_back();
}

bool Workspace::Commit(const std::string& label, gw::Document before) {
  if (gw::SameDocument(before, doc_)) return false;
  history_.Push({label, std::move(before), doc_});
  DocumentChanged();
  return true;
}

bool Workspace::Undo() {
  if (task_) return task_->Undo();
  const std::string label = history_.UndoLabel();
  if (!history_.Undo(&doc_)) return false;
  DocumentChanged();
  Say("undid " + label);
  return true;
}

bool Workspace::Redo() {
  if (task_) return task_->Redo();
  const std::string label = history_.RedoLabel();
  if (!history_.Redo(&doc_)) return false;
  DocumentChanged();
  Say("redid " + label);
  return true;
}

Status Workspace::Resize(int width, int height) {
  gw::Document before = doc_;
  if (Status s = gw::Resize(&doc_, width, height); !s) return s;
  Commit("resize to " + std::to_string(width) + "×" + std::to_string(height), std::move(before));
  recorder_.Clear();
  RequestFit();
  return Status::Ok();
}

void Workspace::DocumentChanged() {
  ++document_version_;
  const int n = static_cast<int>(doc_.demos.trajectories.size());
  if (selected_demo_ >= n) selected_demo_ = n - 1;
  if (brush_terrain_ >= static_cast<int>(doc_.world.terrains.size())) brush_terrain_ = 0;
  // a recorded path that no longer fits the world is dropped
  for (const gw::Cell& c : recorder_.Cells())
    if (!doc_.world.Contains(c)) {
      recorder_.Clear();
      break;
    }
  if (gw::Digest(doc_.world) != mdp_digest_) RebuildMdp();
  const bool was_stale = learning_.stale();
  learning_.DocumentChanged(document_version_);
  if (learning_.stale() && !was_stale) Say("the world or the demonstrations changed: the learning run was stopped (press Run to learn again)");
}

void Workspace::RebuildMdp() {
  mdp_digest_ = gw::Digest(doc_.world);
  const std::vector<std::string> old_names = feature_names();
  const Eigen::VectorXd old_weights = weights_;
  Result<engine::TabularMdp> mdp = gw::BuildMdp(doc_.world);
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

void Workspace::RequestPlan() {
  if (!mdp_) return;
  rewards_ = gw::StateRewards(*mdp_, weights_);
  ++rewards_version_;
  plan_request_ = worker_.Request(mdp_, weights_);
}

bool Workspace::WaitForPlan(double seconds) {
  if (!mdp_) return true;
  const bool ok = worker_.WaitFor(plan_request_, std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000)));
  Update();
  return ok;
}

void Workspace::Update() {
  if (task_ && task_->DocumentVersion() != task_version_) {
    task_version_ = task_->DocumentVersion();
    learning_.DocumentChanged(task_version_);
  }
  learning_.Update();
  if (task_) return;  // the gridworld's plan and layers wait until it is active again
  FollowLearner();
  plan_ = worker_.Latest();
  const uint64_t plan_id = plan_ ? plan_->request : 0;
  const bool overlays_changed = overlays_.fill != built_overlays_.fill || overlays_.numbers != built_overlays_.numbers ||
                                (overlays_.numbers && overlays_.arrows != built_overlays_.arrows);
  const bool needs_plan = overlays_.fill == CellFill::kValue;
  if (built_document_ != document_version_ || built_rewards_ != rewards_version_ || overlays_changed ||
      (needs_plan && built_plan_ != plan_id)) {
    RebuildFill();
    built_document_ = document_version_;
    built_rewards_ = rewards_version_;
    built_plan_ = plan_id;
    built_overlays_ = overlays_;
  }
}

void Workspace::RebuildFill() {
  const gw::GridWorld& w = doc_.world;
  fill_layer_.Clear();
  terrain_layer_.Clear();
  gw::DrawTerrain(w, document_version_, &terrain_layer_);
  engine::DrawList scalar;
  const Eigen::VectorXd* values = nullptr;
  if (overlays_.fill == CellFill::kReward || (overlays_.fill == CellFill::kTerrain && overlays_.numbers)) {
    values = rewards_.size() == w.NumCells() ? &rewards_ : nullptr;
    if (values) fill_scale_ = gw::ColorScale::Fit(*values, true);
  } else if (overlays_.fill == CellFill::kValue) {
    values = plan_ && plan_->values.size() == w.NumCells() ? &plan_->values : nullptr;
    if (values) fill_scale_ = gw::ColorScale::Fit(*values, false);
  }
  const bool scalar_fill = overlays_.fill != CellFill::kTerrain && values;
  if (scalar_fill) {
    gw::DrawScalarField(w, *values, fill_scale_, ++field_version_, &fill_layer_);
    // keep the terrain's lines and border over the scalar colours
    fill_layer_.segments = terrain_layer_.segments;
    fill_layer_.polylines = terrain_layer_.polylines;
    if (w.terrains.size() > 1) gw::DrawTerrainBoundaries(w, &fill_layer_);
  } else {
    fill_layer_ = terrain_layer_;
  }
  if (overlays_.numbers && values) {
    const std::vector<uint32_t>& bg = fill_layer_.fields.front().colors;
    gw::DrawCellNumbers(w, *values, bg, 44.0f, &fill_layer_, overlays_.arrows ? 0.22f : 0.0f);
  }
  gw::DrawMarkers(w, &fill_layer_);
}

const engine::DrawList& Workspace::arrows_layer(int stride) {
  const uint64_t plan_id = plan_ ? plan_->request : 0;
  const bool compact = overlays_.numbers && stride == 1;
  if (stride != arrows_stride_ || plan_id != arrows_plan_ || compact != arrows_compact_) {
    arrows_.Clear();
    if (plan_ && plan_->greedy.num_states() == doc_.world.NumCells())
      gw::DrawPolicyArrows(doc_.world, plan_->greedy, stride, &arrows_, compact);
    arrows_stride_ = stride;
    arrows_compact_ = compact;
    arrows_plan_ = plan_id;
  }
  return arrows_;
}

engine::DrawList Workspace::DynamicLayer() const {
  engine::DrawList out;
  const gw::GridWorld& w = doc_.world;
  if (overlays_.demos) {
    const auto& demos = doc_.demos.trajectories;
    for (int pass = 0; pass < 2; ++pass) {
      for (int i = 0; i < static_cast<int>(demos.size()); ++i) {
        const bool selected = i == selected_demo_;
        if (selected != (pass == 1)) continue;  // the selected one on top
        const uint32_t color = DemoColor(i, selected);
        gw::DrawTrajectory(w, demos[i], kWhite, selected ? 9.0f : 7.0f, &out);
        gw::DrawTrajectory(w, demos[i], color, selected ? 5.0f : 3.5f, &out);
      }
    }
  }
  if (!recorder_.Empty()) {
    const engine::Trajectory t = recorder_.ToTrajectory(w);
    gw::DrawTrajectory(w, t, kWhite, 9.0f, &out);
    gw::DrawTrajectory(w, t, kRecording, 5.0f, &out);
    gw::DrawAgent(w, recorder_.Cells().back(), kRecording, &out);
  }
  if (selected_demo_ >= 0 && (playing_ || timeline_ > 0)) {
    const auto& states = doc_.demos.trajectories[selected_demo_].states;
    const int i = std::clamp(static_cast<int>(timeline_), 0, static_cast<int>(states.size()) - 1);
    if (!states.empty()) gw::DrawAgent(w, w.CellOf(states[i]), kSelectedDemo, &out);
  }
  if (rect_anchor_ && rect_corner_) gw::DrawCellRect(*rect_anchor_, *rect_corner_, PackRgba(255, 255, 255), 3.0f, &out);
  if (hovered_) gw::DrawCellRect(*hovered_, *hovered_, PackRgba(255, 255, 255, 220), 2.0f, &out);
  return out;
}

void Workspace::SetTool(Tool tool) {
  tool_ = tool;
  rect_anchor_.reset();
  rect_corner_.reset();
}

void Workspace::SetBrushTerrain(int terrain) {
  if (terrain >= 0 && terrain < static_cast<int>(doc_.world.terrains.size())) brush_terrain_ = terrain;
}

void Workspace::PointerDown(gw::Cell cell) {
  const gw::GridWorld& w = doc_.world;
  const std::string terrain_name =
      brush_terrain_ < static_cast<int>(w.terrains.size()) ? w.terrains[brush_terrain_].name : "?";
  switch (tool_) {
    case Tool::kPan:
      break;
    case Tool::kBrush:
      stroke_before_ = doc_;
      last_stroke_cell_ = cell;
      if (gw::PaintCell(&doc_.world, cell, brush_terrain_)) DocumentChanged();
      break;
    case Tool::kRect:
      rect_anchor_ = rect_corner_ = cell;
      break;
    case Tool::kFill:
      Edit("fill with " + terrain_name, [&](gw::Document& d) { gw::FloodFill(&d.world, cell, brush_terrain_); });
      break;
    case Tool::kStart:
      Edit("toggle start cell", [&](gw::Document& d) { gw::ToggleStart(&d.world, cell); });
      break;
    case Tool::kGoal:
      Edit("set goal", [&](gw::Document& d) { gw::SetGoal(&d.world, cell); });
      break;
    case Tool::kDemo:
      recorder_.Click(w, cell);
      last_stroke_cell_ = cell;
      if (recorder_.ReachedGoal(w)) FinishDemo();
      break;
  }
}

void Workspace::PointerDrag(gw::Cell cell) {
  if (last_stroke_cell_ && *last_stroke_cell_ == cell && tool_ != Tool::kRect) return;
  switch (tool_) {
    case Tool::kBrush: {
      if (!stroke_before_) return;
      // paint every cell on the way, so fast strokes leave no gaps
      const std::vector<gw::Cell> route = gw::ShortestRoute(doc_.world, last_stroke_cell_.value_or(cell), cell);
      bool changed = false;
      for (const gw::Cell& c : route) changed |= gw::PaintCell(&doc_.world, c, brush_terrain_);
      if (changed) DocumentChanged();
      last_stroke_cell_ = cell;
      break;
    }
    case Tool::kRect:
      if (rect_anchor_) rect_corner_ = cell;
      break;
    case Tool::kDemo:
      if (!recorder_.Empty() && last_stroke_cell_) {
        recorder_.Click(doc_.world, cell);
        last_stroke_cell_ = cell;
        if (recorder_.ReachedGoal(doc_.world)) FinishDemo();
      }
      break;
    default:
      break;
  }
}

void Workspace::PointerUp(gw::Cell cell) {
  const gw::GridWorld& w = doc_.world;
  const std::string terrain_name =
      brush_terrain_ < static_cast<int>(w.terrains.size()) ? w.terrains[brush_terrain_].name : "?";
  if (tool_ == Tool::kBrush && stroke_before_) {
    gw::Document before = std::move(*stroke_before_);
    stroke_before_.reset();
    Commit("paint " + terrain_name, std::move(before));
  } else if (tool_ == Tool::kRect && rect_anchor_) {
    const gw::Cell a = *rect_anchor_;
    rect_anchor_.reset();
    rect_corner_.reset();
    Edit("rectangle of " + terrain_name, [&](gw::Document& d) { gw::FillRect(&d.world, a, cell, brush_terrain_); });
  }
  last_stroke_cell_.reset();
}

void Workspace::DriveDemo(int action) {
  if (tool_ != Tool::kDemo) SetTool(Tool::kDemo);
  recorder_.Step(doc_.world, action);
  if (recorder_.ReachedGoal(doc_.world)) FinishDemo();
}

void Workspace::PopDemoCell() { recorder_.Pop(); }

bool Workspace::FinishDemo() {
  if (recorder_.Cells().size() < 2) {
    Say("a demonstration needs at least two cells: click cells or drive with the arrow keys", true);
    return false;
  }
  const engine::Trajectory t = recorder_.ToTrajectory(doc_.world);
  recorder_.Clear();
  Edit("add demonstration", [&](gw::Document& d) {
    if (d.demos.trajectories.empty()) d.demos.source = "human";
    d.demos.trajectories.push_back(t);
  });
  selected_demo_ = static_cast<int>(doc_.demos.trajectories.size()) - 1;
  timeline_ = 0;
  Say("added demonstration " + std::to_string(selected_demo_ + 1) + " (" + std::to_string(t.states.size()) + " cells)");
  return true;
}

Status Workspace::AddExpertDemo() {
  if (!mdp_) return Error{"the world has no valid MDP"};
  if (!HasTrueWeights()) return Error{"this scenario has no true weights, so there is no expert to ask"};
  const engine::Reward reward = engine::LinearReward(*mdp_, doc_.world.true_weights);
  const engine::ValueIterationResult vi = engine::SolveValueIteration(*mdp_, reward);
  const gw::GridWorld& w = doc_.world;
  const int index = static_cast<int>(doc_.demos.trajectories.size());
  // cycle through the start cells so repeated clicks give different demonstrations
  gw::Cell start = gw::DefaultStart(w);
  if (!w.starts.empty()) start = w.starts[index % w.starts.size()];
  else start = w.CellOf(static_cast<engine::StateId>((static_cast<int64_t>(index) * 7919 + w.NumCells() / 3) % w.NumCells()));
  const engine::Trajectory t = gw::GreedyPath(w, vi.greedy, start, 2 * (w.width + w.height));
  Edit("add expert demonstration", [&](gw::Document& d) {
    if (d.demos.trajectories.empty()) d.demos.source = "expert";
    d.demos.trajectories.push_back(t);
  });
  selected_demo_ = static_cast<int>(doc_.demos.trajectories.size()) - 1;
  timeline_ = 0;
  Say("added an expert demonstration (" + std::to_string(t.states.size()) + " cells, greedy under the true weights)");
  return Status::Ok();
}

bool Workspace::DeleteDemo(int index) {
  if (index < 0 || index >= static_cast<int>(doc_.demos.trajectories.size())) return false;
  Edit("delete demonstration " + std::to_string(index + 1),
       [&](gw::Document& d) { d.demos.trajectories.erase(d.demos.trajectories.begin() + index); });
  playing_ = false;
  timeline_ = 0;
  return true;
}

void Workspace::SelectDemo(int index) {
  const int n = static_cast<int>(doc_.demos.trajectories.size());
  selected_demo_ = n == 0 ? -1 : std::clamp(index, 0, n - 1);
  timeline_ = 0;
  playing_ = false;
}

int Workspace::TimelineLength() const {
  if (selected_demo_ < 0) return 0;
  return static_cast<int>(doc_.demos.trajectories[selected_demo_].states.size());
}

void Workspace::SetPlaying(bool playing) {
  if (selected_demo_ < 0) playing = false;
  if (playing && timeline_ >= TimelineLength() - 1) timeline_ = 0;
  playing_ = playing;
}

void Workspace::SetTimeline(float t) { timeline_ = std::clamp(t, 0.0f, std::max(0.0f, TimelineLength() - 1.0f)); }

void Workspace::Tick(float dt) {
  if (task_) {
    task_->Tick(dt);
    return;
  }
  if (!playing_) return;
  timeline_ += dt * 6.0f;  // six cells a second: slow enough to follow on a projector
  if (timeline_ >= TimelineLength() - 1) {
    timeline_ = std::max(0.0f, TimelineLength() - 1.0f);
    playing_ = false;
  }
}

Status Workspace::SetWeights(const Eigen::VectorXd& weights) {
  if (weights.size() != static_cast<int>(feature_names().size()))
    return Error{"expected " + std::to_string(feature_names().size()) + " weights, got " + std::to_string(weights.size())};
  if (!weights.allFinite()) return Error{"weights must be finite numbers"};
  UserSetWeights();
  weights_ = weights;
  RequestPlan();
  return Status::Ok();
}

Status Workspace::SetWeight(const std::string& feature, double value) {
  const auto& names = feature_names();
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == feature || StripPrefix(names[i]) == feature) {
      SetWeightAt(static_cast<int>(i), value);
      return Status::Ok();
    }
  }
  std::string list;
  for (size_t i = 0; i < names.size() && i < 6; ++i) list += (i ? ", " : "") + names[i];
  return Error{"no feature \"" + feature + "\" (features: " + list + (names.size() > 6 ? ", ..." : "") + ")"};
}

void Workspace::SetWeightAt(int index, double value) {
  if (index < 0 || index >= weights_.size() || !std::isfinite(value)) return;
  UserSetWeights();
  weights_[index] = value;
  RequestPlan();
}

void Workspace::ResetWeights() {
  UserSetWeights();
  ApplyTrueWeights();
}

void Workspace::ApplyTrueWeights() {
  const int k = static_cast<int>(feature_names().size());
  weights_ = HasTrueWeights() ? doc_.world.true_weights : Eigen::VectorXd::Zero(k);
  RequestPlan();
}

}  // namespace apprentice::gui

namespace apprentice::gui {

void Workspace::UserSetWeights() {
  if (learning_.HasRun() && learning_.scene_follows()) {
    learning_.SetSceneFollows(false);
    Say("the scene shows the what-if weights now (Learn tab: \"Scene shows the learned weights\" to follow the timeline again)");
  }
}

void Workspace::FollowLearner() {
  if (!learning_.scene_follows()) return;
  RecordPtr r = learning_.SelectedRecord();
  if (!r || r == applied_record_ || r->weights.size() != weights_.size() || !r->weights.allFinite()) return;
  if (learning_.run()->feature_names != feature_names()) return;  // a stale run of another world
  applied_record_ = r;
  // w ≈ 0 (projection once μ̄ reaches μ_E) is shown as exactly 0, not as amplified round-off
  weights_ = r->weights.cwiseAbs().maxCoeff() < 1e-12 ? Eigen::VectorXd::Zero(r->weights.size()) : r->weights;
  applied_weights_ = weights_;
  RequestPlan();
}

void Workspace::SetSceneFollowsLearner(bool on) {
  learning_.SetSceneFollows(on);
  applied_record_.reset();
  FollowLearner();
}

std::string Workspace::WeightsSource() const {
  if (learning_.scene_follows() && applied_record_ && learning_.run() && applied_weights_.size() == weights_.size() &&
      applied_weights_ == weights_)
    return "the weights of iteration " + std::to_string(applied_record_->iteration);
  return "the what-if weights";
}

Status Workspace::LearnRun() {
  if (Status s = learning_.Run(Builder()); !s) return s;
  if (task_) {
    overlays_.learned_path = true;  // the planned behaviour of each iteration, over the world
    return Status::Ok();
  }
  if (learning_.scene_follows() && overlays_.fill == CellFill::kTerrain) {
    overlays_.fill = CellFill::kReward;  // what a teacher wants to see: the learned reward and its policy
    overlays_.arrows = true;
  }
  applied_record_.reset();
  Update();
  return Status::Ok();
}

Status Workspace::LearnStep() {
  if (Status s = learning_.Step(Builder()); !s) return s;
  if (task_) {
    overlays_.learned_path = true;
    return Status::Ok();
  }
  applied_record_.reset();
  Update();
  return Status::Ok();
}

Status Workspace::LearnIterations(int n, double seconds) {
  if (Status s = learning_.StepAndWait(n, seconds, Builder()); !s) return s;
  if (task_) overlays_.learned_path = true;
  Update();
  return Status::Ok();
}

Status Workspace::Compare(const std::vector<std::string>& ids) {
  return learning_.StartCompare(ids, Builder());
}

Status Workspace::ExportIterations(const std::string& path) const {
  const LearnerRun* run = learning_.run();
  if (!run || learning_.records().empty()) return Error{"nothing to export: run a learner first (Learn tab)"};
  return learners::SaveIterationRecordsCsv(path, run->feature_names, run->mu_expert, learning_.records());
}

Status Workspace::SaveLearningResult(const std::string& path) const {
  const LearnerRun* run = learning_.run();
  if (!run || !run->snapshot || learning_.records().empty()) return Error{"no learning result yet: run a learner first (Learn tab)"};
  learners::LearningRun out;
  out.algorithm = run->learner_id;
  if (const learners::LearnerInfo* info = learning_.Find(run->learner_id))
    out.options = learners::ParamsJson(*info, run->params);
  out.scenario = DocumentName();
  char digest[20];
  std::snprintf(digest, sizeof digest, "%016llx", static_cast<unsigned long long>(gw::Digest(doc_.world)));
  out.scenario_digest = learning_.stale() || task_ ? "" : digest;
  out.feature_names = run->feature_names;
  out.gamma = run->mdp ? run->mdp->gamma : 0.99;
  out.scaled = run->scaled;
  out.mu_expert = run->mu_expert;
  out.demonstrations = engine::Json{{"count", run->demonstrations.size()}, {"source", "workbench"}};
  out.history = learning_.records();
  out.learned = run->snapshot->learned;
  for (const RecordPtr& r : out.history) out.seconds += r->seconds;
  return learners::SaveLearningRun(path, out);
}

}  // namespace apprentice::gui
