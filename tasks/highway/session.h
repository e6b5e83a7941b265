#pragma once
// The highway task in the workbench (Abbeel & Ng 2004 §5.2; docs/highway.md): a road and its
// demonstrations as one undoable document, driving a demonstration from the keyboard (← → change
// the target lane, off-road lanes included) recorded at 10 Hz, replaying one, the scripted styles'
// demonstrations, learning runs over the discretised MDP, and the learned driver taking the wheel
// in the demonstration's traffic or in traffic never seen. The scene is the road from above,
// scrolling with the ego car. No ImGui here (tasks/task.h). UI thread only.

#include <Eigen/Core>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tasks/document.h"
#include "tasks/highway/learning.h"
#include "tasks/highway/road.h"
#include "tasks/task.h"

namespace apprentice::tasks::highway {

/// A session on the shipped training road with the nice demonstration.
std::unique_ptr<Task> MakeHighwayTask();

/// The hand-written weights of a style (docs/highway.md, "Experts"): the reward whose optimal
/// policy is the task's Expert. Empty for an unknown style.
Eigen::VectorXd StyleWeights(const std::string& style);

class HighwayTask final : public Task {
 public:
  struct Doc {
    Road road;
    std::vector<Demonstration> demos;
    uint64_t road_id = 0, demos_id = 0;
  };
  /// What drives the car the scene shows.
  enum class Mode { kIdle, kDriving, kReplay, kLearned };

  HighwayTask();
  ~HighwayTask() override;

  // ---- Task ----
  std::string Id() const override { return "highway"; }
  std::string DocumentName() const override { return doc_.road.name; }
  bool Dirty() const override { return versions_.Dirty({doc_.road_id, doc_.demos_id}); }
  std::string Path() const override { return path_; }
  std::string DemonstrationsPath() const override { return demos_path_; }
  std::vector<TaskPreset> Presets() const override;
  Status OpenPreset(const std::string& id) override;
  Status Open(const std::string& path) override;
  Status Save(const std::string& path) override;
  Status OpenDemonstrations(const std::string& path) override;
  Status SaveDemonstrations(const std::string& path) override;
  bool CanUndo() const override { return undo_.CanUndo(); }
  bool CanRedo() const override { return undo_.CanRedo(); }
  std::string UndoLabel() const override { return undo_.UndoLabel(); }
  std::string RedoLabel() const override { return undo_.RedoLabel(); }
  bool Undo() override { return Restore(true); }
  bool Redo() override { return Restore(false); }
  uint64_t DocumentVersion() const override { return versions_.version(); }
  std::optional<uint64_t> ContentHash() const override;
  /// add-style-demonstration (seed picks the style), delete-demonstration, traffic-spacing
  /// (session.cpp).
  std::vector<std::string> EditKinds() const override;
  Status ApplyEdit(const std::string& kind, uint64_t seed) override;
  std::array<engine::Vec2, 2> Bounds() const override;
  void Draw(engine::DrawList* out) override;
  std::string Caption() const override;
  std::vector<LegendEntry> Legend(bool learned) const override;
  std::string StatusText() const override;
  void PointerDown(engine::Vec2, const KeyInput&) override {}
  void PointerDrag(engine::Vec2, const KeyInput&) override {}
  void PointerUp(engine::Vec2, const KeyInput&) override {}
  void Hover(std::optional<engine::Vec2>) override {}
  void Keys(const KeyInput& keys, double dt) override;
  void Tick(double dt) override;
  bool Animating() const override { return mode_ != Mode::kIdle; }
  std::vector<std::pair<std::string, std::string>> KeyHelp() const override;
  std::vector<learners::LearnerInfo> Learners() const override { return HighwayLearners(); }
  Result<learners::BuiltRun> BuildRun(const learners::LearnerInfo& info, const learners::ParamValues& params) override;
  void ShowLearning(const learners::LearnerRun* run, const learners::RecordPtr& record, bool scene_follows,
                    bool refresh) override;
  bool LearningStarted(bool run, bool scene_follows) override;
  /// Imitation learning on the road (session_drive.cpp); the expert drives the first
  /// demonstration's style ("nice" for keyboard demonstrations or none).
  std::unique_ptr<imitation::Environment> MakeEnvironment() const override;
  std::unique_ptr<imitation::Expert> MakeExpert() const override;
  const imitation::HumanControl* Human() const override;
  std::optional<Status> Command(const std::vector<std::string>& words, const CommandPaths& paths) override;
  std::optional<std::string> ExpectValue(const std::string& what) const override;
  engine::Json Report() const override;

  // ---- what the tabs and scripts read and do ----
  const Road& road() const { return doc_.road; }
  const std::vector<Demonstration>& demos() const { return doc_.demos; }
  Mode mode() const { return mode_; }
  /// Adds `style`'s scripted demonstration on the road's training traffic (one undo step).
  Status AddStyleDemonstration(const std::string& style);
  Status DeleteDemonstration(int i);
  /// Starts a keyboard demonstration of road().demo_steps steps in the training traffic.
  Status BeginDrive();
  /// Ends the drive: keeps what was driven as a demonstration (one undo step) when `keep`.
  Status EndDrive(bool keep);
  /// Backspace: takes back the last `steps` steps of the drive (30: 3 s), replaying the kept ones
  /// in the same traffic, so the car, its trail and its μ are as they were then (issue 20).
  Status RewindDrive(int steps = 30);
  /// The keyboard's input path: ← (−1) or → (+1) moves the target lane (what Keys does).
  void SteerKeys(int delta);
  Status Replay(int i);
  /// The learned driver (the run's π̃) in the demonstration's traffic (`unseen` false) or the
  /// road's test traffic.
  Status DriveLearned(bool unseen);
  void Stop();
  /// Simulation steps per second of the scene (10: real time).
  void SetRate(double steps_per_second) { rate_ = steps_per_second; }
  /// Runs the scene's drive `steps` steps at once (scripts, goldens).
  void Advance(int steps);
  /// μ of what the scene's car has driven so far ((1−γ)Σγ^tφ), μ̂_E of the demonstrations.
  const Eigen::VectorXd& drive_mu() const { return drive_mu_; }
  Eigen::VectorXd DemoMu() const { return EmpiricalMu(doc_.demos); }
  const Simulator* sim() const { return sim_ ? &*sim_ : nullptr; }
  const std::string& message() const { return message_; }

 private:
  void Say(std::string text, bool error = false);
  void Commit(Doc before, std::string label, bool road_changed, bool demos_changed);
  bool Restore(bool undo);
  void ReplaceDocument(Doc doc);
  void StartSim(const TrafficSettings& traffic, uint64_t seed, Mode mode);
  void StepSim();
  int NextAction();
  void DrawRoad(engine::DrawList* out) const;
  void DrawPanel(engine::DrawList* out) const;
  std::shared_ptr<const engine::TabularMdp> Mdp() const;  // cached per traffic settings

  Doc doc_;
  UndoStack<Doc> undo_;
  DocumentVersions versions_;
  std::string path_, demos_path_;
  std::string message_;
  bool message_error_ = false;

  // the scene's drive
  Mode mode_ = Mode::kIdle;
  std::optional<Simulator> sim_;
  std::deque<engine::Vec2> trail_;  // (lateral m, road m) of the last 3 s
  Eigen::VectorXd drive_mu_;
  double discount_ = 1.0;
  double accumulator_ = 0.0;
  double rate_ = 10.0;
  int steer_target_ = 2;
  int replay_index_ = -1;
  Demonstration recording_;
  int drive_steps_ = 0;  // the length of the drive (recording, replay, learned)

  // learning
  mutable std::shared_ptr<const engine::TabularMdp> mdp_;
  mutable TrafficSettings mdp_traffic_;
  std::shared_ptr<const engine::Policy> learned_policy_;
  Eigen::VectorXd learned_weights_;
  std::string learned_label_;
  bool learned_unseen_ = false;
};

}  // namespace apprentice::tasks::highway
