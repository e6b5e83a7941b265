#pragma once
// The workbench's state and every operation on it that a menu, a shortcut, a view or a script
// can trigger: the active task's document (files, undo/redo, dirty), learning (gui/learning.h),
// the camera, the side panel's tabs, the status bar's message and the recent files. The
// gridworld's own state and operations live in its Task (tasks/gridworld/session.h); nothing
// here calls ImGui or GL. UI thread only.

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/draw_list.h"
#include "gui/learning.h"
#include "gui/render/camera.h"
#include "tasks/gridworld/session.h"
#include "tasks/task.h"

namespace apprentice::gui {

namespace gw = tasks::gridworld;
using engine::KeyInput;
using gw::CellFill;
using gw::DemoColor;
using gw::FillName;
using gw::GridworldTask;
using gw::ParseTool;
using gw::Tool;
using gw::ToolName;
using tasks::CommandPaths;
using tasks::LegendEntry;
using tasks::ParseNumber;
using tasks::Task;
using tasks::TaskPreset;

/// The side panel's tabs.
enum class PanelTab { kEdit, kDemos, kWeights, kLearn, kView };

/// The Learn tab's inner tabs (kNone: leave the selection alone).
enum class LearnTab { kNone, kParameters, kWeights, kPlots, kCompare };

/// What the scene shows of learning, for every task (the gridworld's cell overlays are its own:
/// GridworldTask::overlays()).
struct Overlays {
  bool learned_path = false;  ///< the learned behaviour's path at the timeline's iteration
};

/// A message for the status bar (errors stay until the next message).
struct Message {
  std::string text;
  bool error = false;
};

/// Presets offered in File ▸ New: id (scripts) and label (menu).
struct Preset {
  std::string id;
  std::string label;
};

/// See the file comment. UI thread only.
///
/// The active task: the gridworld (task() is null) or another Task the workspace owns; the
/// document operations below go to the active one, while the gridworld's document waits
/// unchanged underneath.
class Workspace {
 public:
  Workspace();
  ~Workspace();

  // ---- the task ----
  /// The active task other than the gridworld, or null.
  Task* task() const { return task_.get(); }
  /// The active task, the gridworld included.
  Task& active() const { return task_ ? *task_ : *gridworld_; }
  /// The gridworld (active or waiting underneath).
  GridworldTask& gridworld() { return *gridworld_; }
  const GridworldTask& gridworld() const { return *gridworld_; }
  std::string TaskId() const { return active().Id(); }
  /// Switches to `session` (null: back to the gridworld): the learner catalog becomes the task's,
  /// the run is reset, the camera fits the new world.
  void SetTask(std::unique_ptr<Task> session);
  std::string DocumentName() const { return active().DocumentName(); }
  bool CanUndo() const { return active().CanUndo(); }
  bool CanRedo() const { return active().CanRedo(); }
  std::string UndoLabel() const { return active().UndoLabel(); }
  std::string RedoLabel() const { return active().RedoLabel(); }
  /// The active document is unsaved, or the gridworld's is (it stays while another task is active).
  bool AnythingUnsaved() const { return Dirty() || gridworld_->Dirty(); }
  /// The active task's presets (File ▸ New).
  std::vector<Preset> TaskPresets() const;

  // ---- document and files ----
  /// True when the document differs from what was last opened or saved.
  bool Dirty() const { return active().Dirty(); }
  /// The scenario file the document came from or was saved to ("" for a preset never saved).
  std::string path() const { return active().Path(); }
  std::string demos_path() const { return active().DemonstrationsPath(); }
  /// Replaces the document by a preset of the active task.
  Status OpenPreset(const std::string& id);
  /// Loads a scenario; on failure the current document is kept and the error is returned.
  Status OpenScenario(const std::string& path);
  /// Saves the scenario atomically; on failure nothing is lost and the document stays unsaved.
  Status SaveScenario(const std::string& path);
  /// Replaces the gridworld's document by one recovered from an autosave; it stays unsaved
  /// (dirty) and remembers `path` (the file it came from, "" for none).
  void OpenRecovered(gw::Document doc, std::string path);
  /// Loads demonstrations recorded in this world (replacing the list, undoably).
  Status OpenDemonstrations(const std::string& path);
  Status SaveDemonstrations(const std::string& path);
  /// Recently opened or saved scenario files, newest first.
  const std::deque<std::string>& recent() const { return recent_; }
  void SetRecent(std::deque<std::string> recent) { recent_ = std::move(recent); }
  bool Undo() { return active().Undo(); }
  bool Redo() { return active().Redo(); }
  /// The gridworld's Resize; the camera fits the new size.
  Status Resize(int width, int height);

  /// Advances the active task by `dt` seconds (called every frame).
  void Tick(float dt) { active().Tick(dt); }
  /// Blocks until the gridworld's plan for its current weights is in (scripts, tests). False on timeout.
  bool WaitForPlan(double seconds);
  /// Call once per frame: picks up learning's snapshots and new plans.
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
  const Message& message() const { return message_; }
  void Say(std::string text, bool error = false) { message_ = {std::move(text), error}; }
  /// The active document's version (views cache on it).
  uint64_t document_version() const { return active().DocumentVersion(); }

 private:
  void FollowLearner();
  void GridworldChanged();
  void UserSetWeights();
  void RememberRecent(const std::string& path);
  RunBuilder Builder();

  std::unique_ptr<GridworldTask> gridworld_;
  std::unique_ptr<Task> task_;
  uint64_t task_version_ = 0;  // the session's DocumentVersion() Learning last heard of
  std::deque<std::string> recent_;

  Learning learning_;
  RecordPtr applied_record_;  // the learned record whose weights the scene shows
  Eigen::VectorXd applied_weights_;  // what was applied from it

  Overlays overlays_;
  PanelTab panel_ = PanelTab::kWeights;
  bool force_panel_ = true;
  LearnTab learn_tab_ = LearnTab::kParameters;
  bool force_learn_tab_ = false;
  Camera2D camera_;
  bool fit_requested_ = true;
  Message message_;
};

}  // namespace apprentice::gui
