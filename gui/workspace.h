#pragma once
// The workbench's state and every operation on it that a menu, a shortcut, a view or a script
// can trigger: the document (world + demonstrations) with undo/redo, files, tools, the
// demonstration being laid, replay, the what-if weights and their plan, overlays. Views read and
// change the workspace; nothing here calls ImGui or GL. UI thread only (the plan is solved on the
// PlanWorker's thread and read back through immutable snapshots).

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/draw_list.h"
#include "engine/mdp.h"
#include "gui/learning.h"
#include "gui/plan_worker.h"
#include "gui/render/camera.h"
#include "tasks/gridworld/gridworld.h"
#include "tasks/gridworld/gridworld_draw.h"
#include "tasks/gridworld/gridworld_editor.h"
#include "tasks/task.h"

namespace apprentice::gui {

namespace gw = tasks::gridworld;
using engine::KeyInput;
using tasks::CommandPaths;
using tasks::LegendEntry;
using tasks::ParseNumber;
using tasks::Task;
using tasks::TaskPreset;

/// Editing and demonstrating tools of the scene view.
enum class Tool { kPan, kBrush, kRect, kFill, kStart, kGoal, kDemo };
/// What colours the cells.
enum class CellFill { kTerrain, kReward, kValue };
/// The side panel's tabs.
enum class PanelTab { kEdit, kDemos, kWeights, kLearn, kView };

/// The Learn tab's inner tabs (kNone: leave the selection alone).
enum class LearnTab { kNone, kParameters, kWeights, kPlots, kCompare };

/// Name used by scripts and the UI ("brush", "rect", ...); ParseTool returns nullopt if unknown.
const char* ToolName(Tool tool);
std::optional<Tool> ParseTool(const std::string& name);
const char* FillName(CellFill fill);

/// Overlays the scene view draws over the cells.
struct Overlays {
  CellFill fill = CellFill::kTerrain;
  bool arrows = false;   ///< greedy-policy arrows of the what-if plan
  bool demos = true;     ///< the demonstrations
  bool numbers = false;  ///< reward/value numbers written in the cells (when large enough)
  bool rollouts = true;  ///< Compare: each compared learner's learned path, with a legend
  bool learned_path = false;  ///< the learned behaviour's path at the timeline's iteration
};

/// A message for the status bar (errors stay until the next message).
struct Message {
  std::string text;
  bool error = false;
};

/// The colour demonstration `index` is drawn in (the selected one is always magenta).
uint32_t DemoColor(int index, bool selected);

/// Presets offered in File ▸ New: id (scripts) and label (menu).
struct Preset {
  std::string id;
  std::string label;
};
const std::vector<Preset>& Presets();

/// See the file comment. UI thread only.
///
/// The active task: the gridworld is built in (task() is null); another task is a Task the
/// workspace owns, and then the document operations below (files, undo, dirty, presets, learning)
/// go to it, while the gridworld's document waits unchanged underneath.
class Workspace {
 public:
  Workspace();
  ~Workspace();

  // ---- the task ----
  /// The active task other than the gridworld, or null.
  Task* task() const { return task_.get(); }
  /// "gridworld" or the session's id.
  std::string TaskId() const { return task_ ? task_->Id() : "gridworld"; }
  /// Switches to `session` (null: back to the gridworld): the learner catalog becomes the task's,
  /// the run is reset, the camera fits the new world.
  void SetTask(std::unique_ptr<Task> session);
  /// The world's name: the gridworld's or the session's document.
  std::string DocumentName() const { return task_ ? task_->DocumentName() : doc_.world.name; }
  bool CanUndo() const { return task_ ? task_->CanUndo() : history_.CanUndo(); }
  bool CanRedo() const { return task_ ? task_->CanRedo() : history_.CanRedo(); }
  std::string UndoLabel() const { return task_ ? task_->UndoLabel() : history_.UndoLabel(); }
  std::string RedoLabel() const { return task_ ? task_->RedoLabel() : history_.RedoLabel(); }
  /// The active document is unsaved, or the gridworld's is (it stays while another task is active).
  bool AnythingUnsaved() const { return Dirty() || history_.Revision() != saved_revision_; }
  /// The active task's presets (File ▸ New).
  std::vector<Preset> TaskPresets() const;

  // ---- document and files ----
  const gw::Document& doc() const { return doc_; }
  const gw::GridWorld& world() const { return doc_.world; }
  const gw::EditHistory& history() const { return history_; }
  /// True when the document differs from what was last opened or saved.
  bool Dirty() const { return task_ ? task_->Dirty() : history_.Revision() != saved_revision_; }
  /// The scenario file the document came from or was saved to ("" for a preset never saved).
  std::string path() const { return task_ ? task_->Path() : path_; }
  std::string demos_path() const { return task_ ? task_->DemonstrationsPath() : demos_path_; }
  /// Replaces the document by a preset (toy-navigation, abbeel-ng-32, abbeel-ng-128, empty).
  Status OpenPreset(const std::string& id);
  /// Loads a scenario; on failure the current document is kept and the error is returned.
  Status OpenScenario(const std::string& path);
  /// Saves the scenario atomically; on failure nothing is lost and the document stays unsaved.
  Status SaveScenario(const std::string& path);
  /// Replaces the document by one recovered from an autosave; it stays unsaved (dirty) and
  /// remembers `path` (the file it came from, "" for none).
  void OpenRecovered(gw::Document doc, std::string path);
  /// Loads demonstrations recorded in this world (replacing the list, undoably).
  Status OpenDemonstrations(const std::string& path);
  Status SaveDemonstrations(const std::string& path);
  /// Recently opened or saved scenario files, newest first.
  const std::deque<std::string>& recent() const { return recent_; }
  void SetRecent(std::deque<std::string> recent) { recent_ = std::move(recent); }

  // ---- edits (each one is an undoable command) ----
  /// Applies `edit` to a copy of the document and records it under `label` when it changed.
  template <typename F>
  bool Edit(const std::string& label, F&& edit) {
    gw::Document before = doc_;
    edit(doc_);
    return Commit(label, std::move(before));
  }
  /// Records the change from `before` to the current document; false when nothing changed.
  bool Commit(const std::string& label, gw::Document before);
  bool Undo();
  bool Redo();
  Status Resize(int width, int height);

  // ---- tools ----
  Tool tool() const { return tool_; }
  void SetTool(Tool tool);
  int brush_terrain() const { return brush_terrain_; }
  void SetBrushTerrain(int terrain);
  /// Begins a brush stroke or rectangle at `cell` (mouse pressed on the canvas).
  void PointerDown(gw::Cell cell);
  /// The pointer moved to `cell` with the button held.
  void PointerDrag(gw::Cell cell);
  /// The button was released (ends a stroke or a rectangle).
  void PointerUp(gw::Cell cell);
  /// The corner where the current rectangle drag began (for the preview).
  std::optional<gw::Cell> rect_anchor() const { return rect_anchor_; }
  std::optional<gw::Cell> rect_corner() const { return rect_corner_; }

  // ---- demonstrations ----
  const gw::PathRecorder& recorder() const { return recorder_; }
  /// Arrow-key driving (actions 0 east, 1 north, 2 west, 3 south).
  void DriveDemo(int action);
  /// Removes the last laid cell.
  void PopDemoCell();
  /// Adds the path being laid to the demonstrations (undoable); false when it has < 2 cells.
  bool FinishDemo();
  void CancelDemo() { recorder_.Clear(); }
  /// Adds the greedy path under the true weights from the first start cell; fails when the
  /// scenario has no true weights.
  Status AddExpertDemo();
  /// Deletes demonstration i (undoable).
  bool DeleteDemo(int index);
  int selected_demo() const { return selected_demo_; }
  void SelectDemo(int index);

  // ---- replay of the selected demonstration ----
  bool playing() const { return playing_; }
  void SetPlaying(bool playing);
  /// Replay position in steps (0 .. length − 1).
  float timeline() const { return timeline_; }
  void SetTimeline(float t);
  int TimelineLength() const;
  /// Advances the replay by `dt` seconds (called every frame).
  void Tick(float dt);

  // ---- what-if weights and the plan ----
  const std::vector<std::string>& feature_names() const { return mdp_ ? mdp_->feature_names : no_names_; }
  const Eigen::VectorXd& weights() const { return weights_; }
  bool HasTrueWeights() const { return doc_.world.true_weights.size() == static_cast<int>(feature_names().size()) && !feature_names().empty(); }
  /// Sets every weight (sizes must match) and re-plans.
  Status SetWeights(const Eigen::VectorXd& weights);
  Status SetWeight(const std::string& feature, double value);
  void SetWeightAt(int index, double value);
  /// What-if weights := the scenario's true weights (zeros when unknown).
  void ResetWeights();
  /// r(s) = w·φ(s) for the current weights (computed on the UI thread; it is one sparse product).
  const Eigen::VectorXd& rewards() const { return rewards_; }
  /// The newest plan; it may be for older weights while `PlanPending()`.
  std::shared_ptr<const PlanSnapshot> plan() const { return plan_; }
  bool PlanPending() const { return !plan_ || plan_->request != plan_request_; }
  /// Blocks until the plan for the current weights is in (scripts, tests). False on timeout.
  bool WaitForPlan(double seconds);
  const std::shared_ptr<const engine::TabularMdp>& mdp() const { return mdp_; }
  /// Call once per frame: picks up new plans and rebuilds what depends on them.
  void Update();

  // ---- learning (gui/learning.h): the learner panel, timeline, Teach, Compare ----
  Learning& learning() { return learning_; }
  const Learning& learning() const { return learning_; }
  /// Run / Step on the current document (the first Run also shows the reward heatmap and arrows).
  Status LearnRun();
  Status LearnStep();
  /// Scripts: exactly n more iterations, waiting for each.
  Status LearnIterations(int n, double seconds);
  Status Compare(const std::vector<std::string>& ids);
  /// The scene's heatmap and arrows show the learned weights of the timeline's iteration (on) or
  /// the what-if weights (off). Setting a what-if weight by hand turns it off while a run exists.
  void SetSceneFollowsLearner(bool on);
  /// What the scene's weights are, for captions: "the what-if weights" or "the weights of
  /// iteration 7" (the learner's, at the timeline).
  std::string WeightsSource() const;
  /// The run's iteration records as CSV (learners::SaveIterationRecordsCsv).
  Status ExportIterations(const std::string& path) const;
  /// The run as a learning-result file (learners::SaveLearningRun).
  Status SaveLearningResult(const std::string& path) const;

  // ---- view state ----
  Overlays& overlays() { return overlays_; }
  const Overlays& overlays() const { return overlays_; }
  PanelTab panel() const { return panel_; }
  /// Sets the tab the side panel shows; `force_panel` makes the next frame select it.
  void SetPanel(PanelTab tab) { panel_ = tab, force_panel_ = true; }
  bool TakeForcePanel() { bool f = force_panel_; force_panel_ = false; return f; }
  /// The Learn tab's inner tab a script asked for (selected on the next frame).
  LearnTab learn_tab() const { return learn_tab_; }
  void SetLearnTab(LearnTab tab) { learn_tab_ = tab, force_learn_tab_ = true; }
  bool TakeForceLearnTab() { bool f = force_learn_tab_; force_learn_tab_ = false; return f; }
  Camera2D& camera() { return camera_; }
  /// Asks the scene view to fit the world on its next frame.
  void RequestFit() { fit_requested_ = true; }
  bool TakeFitRequest() { bool f = fit_requested_; fit_requested_ = false; return f; }
  std::optional<gw::Cell> hovered() const { return hovered_; }
  void SetHovered(std::optional<gw::Cell> cell) { hovered_ = cell; }
  const Message& message() const { return message_; }
  void Say(std::string text, bool error = false) { message_ = {std::move(text), error}; }

  // ---- draw data (rebuilt only when what they show changes) ----
  const engine::DrawList& terrain_layer() const { return terrain_layer_; }
  const engine::DrawList& fill_layer() const { return fill_layer_; }
  const engine::DrawList& arrows_layer(int stride);
  /// Demonstrations, the path being laid, the replay agent, tool previews.
  engine::DrawList DynamicLayer() const;
  /// The colour scale of the fill layer (for the legend).
  const gw::ColorScale& fill_scale() const { return fill_scale_; }
  /// Increments whenever the document changes (views cache on it).
  uint64_t document_version() const { return document_version_; }

 private:
  void DocumentChanged();  // world or demos replaced or edited
  void RebuildMdp();
  void RequestPlan();
  void RebuildFill();
  void FollowLearner();
  void ApplyTrueWeights();
  void UserSetWeights();
  void RememberRecent(const std::string& path);
  void Reset(gw::Document doc, std::string path);
  RunBuilder Builder();

  std::unique_ptr<Task> task_;
  uint64_t task_version_ = 0;  // the session's DocumentVersion() Learning last heard of

  gw::Document doc_;
  gw::EditHistory history_;
  int64_t saved_revision_ = 0;
  std::string path_;
  std::string demos_path_;
  std::deque<std::string> recent_;
  uint64_t mdp_digest_ = 0;
  std::shared_ptr<const engine::TabularMdp> mdp_;
  std::vector<std::string> no_names_;

  Tool tool_ = Tool::kDemo;
  int brush_terrain_ = 0;
  std::optional<gw::Document> stroke_before_;
  std::optional<gw::Cell> last_stroke_cell_;
  std::optional<gw::Cell> rect_anchor_, rect_corner_;
  gw::PathRecorder recorder_;
  int selected_demo_ = -1;
  bool playing_ = false;
  float timeline_ = 0.0f;

  Eigen::VectorXd weights_;
  Eigen::VectorXd rewards_;
  PlanWorker worker_;
  uint64_t plan_request_ = 0;
  std::shared_ptr<const PlanSnapshot> plan_;

  Learning learning_;
  RecordPtr applied_record_;  // the learned record whose weights the scene shows
  Eigen::VectorXd applied_weights_;  // what was applied from it

  Overlays overlays_;
  Overlays built_overlays_;
  PanelTab panel_ = PanelTab::kWeights;
  bool force_panel_ = true;
  LearnTab learn_tab_ = LearnTab::kParameters;
  bool force_learn_tab_ = false;
  Camera2D camera_;
  bool fit_requested_ = true;
  std::optional<gw::Cell> hovered_;
  Message message_;

  uint64_t document_version_ = 1;
  uint64_t field_version_ = 1;
  uint64_t built_plan_ = 0;
  uint64_t built_document_ = 0;
  uint64_t built_rewards_ = 0;
  uint64_t rewards_version_ = 1;
  engine::DrawList terrain_layer_;
  engine::DrawList fill_layer_;
  engine::DrawList arrows_;
  int arrows_stride_ = 0;
  bool arrows_compact_ = false;
  uint64_t arrows_plan_ = 0;
  gw::ColorScale fill_scale_;
};

}  // namespace apprentice::gui
