#pragma once
// The helicopter task in the workbench (docs/helicopter.md): an airfield (the manoeuvre, the
// gusts, the controller's test seed) and the teacher's flights as one undoable document; the
// apprenticeship loop (learning.h) run on a worker thread (engine::LatestWorker) for each document
// version, cancellable (Escape, or an edit superseding it), its progress in the scene and the
// status line; the scene shows the flights aligned in time, the target, the reward weights, and
// the receding-horizon iLQR flying live in the true simulator at 100 Hz beside the best
// demonstration; V switches to the aligned demonstrations as time plots (before and after DTW).
// Keyboard flying (environment.h's mapping): F starts a flight from the target's first state,
// Enter keeps it as a demonstration, Escape discards it. No ImGui here.
//
// Threads: every member is for the UI thread; only the learning job runs on the worker, on copies
// of the document. The scene never waits for it. Hosted by the workbench (a TaskHost with
// document_changed), the imitation capabilities (MakeEnvironment, MakeExpert, Human) offer what is
// learned now and nothing while learning; unhosted (library use, tests, the CLI) they and
// Learned() wait for the learning of the current document, as Report() and script commands do.

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "engine/worker.h"
#include "tasks/document.h"
#include "tasks/helicopter/environment.h"
#include "tasks/helicopter/learning.h"
#include "tasks/task.h"

namespace apprentice::tasks::helicopter {

/// A session on the flip preset with its shipped teacher flights.
std::unique_ptr<Task> MakeHelicopterTask();

class HelicopterTask final : public Task {
 public:
  struct Doc {
    Airfield airfield;
    std::vector<Flight> flights;
    uint64_t world_id = 0, flights_id = 0;
  };
  enum class Mode { kReplay, kFlying };
  enum class View { kAirfield, kAligned };

  HelicopterTask();
  ~HelicopterTask() override;

  std::string Id() const override { return "helicopter"; }
  std::string DocumentName() const override { return doc_.airfield.name; }
  bool Dirty() const override { return versions_.Dirty({doc_.world_id, doc_.flights_id}); }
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
  /// add-teacher-flight (seed picks the pilot's flaws and gusts), delete-flight, gust (±0.2 m/s)
  std::vector<std::string> EditKinds() const override { return {"add-teacher-flight", "delete-flight", "gust"}; }
  Status ApplyEdit(const std::string& kind, uint64_t seed) override;
  std::array<engine::Vec2, 2> Bounds() const override;
  void Draw(engine::DrawList* out) override;  // session_draw.cpp
  std::string Caption() const override;
  std::vector<LegendEntry> Legend(bool learned) const override;
  std::string StatusText() const override;
  void PointerDown(engine::Vec2, const KeyInput&) override {}
  void PointerDrag(engine::Vec2, const KeyInput&) override {}
  void PointerUp(engine::Vec2, const KeyInput&) override {}
  void Hover(std::optional<engine::Vec2>) override {}
  void Keys(const KeyInput& keys, double dt) override;
  void Tick(double dt) override;
  std::vector<std::pair<std::string, std::string>> KeyHelp() const override;
  bool WaitForBackground(double seconds) override;
  /// Behavioural cloning and DAgger of the LQR expert (the imitation learners; no IRL planner).
  std::vector<learners::LearnerInfo> Learners() const override;
  Result<learners::BuiltRun> BuildRun(const learners::LearnerInfo& info, const learners::ParamValues& params) override;
  bool LearningStarted(bool, bool) override { return false; }
  std::unique_ptr<imitation::Environment> MakeEnvironment() const override;
  std::unique_ptr<imitation::Expert> MakeExpert() const override;
  const imitation::HumanControl* Human() const override;
  std::optional<Status> Command(const std::vector<std::string>& words, const CommandPaths& paths) override;
  const CommandTable* Commands() const override;
  std::optional<std::string> ExpectValue(const std::string& what) const override;
  engine::Json Report() const override;

  // ---- what scripts and tests read and do ----
  const Doc& doc() const { return doc_; }
  Mode mode() const { return mode_; }
  /// The apprenticeship loop on the current document: waits for the worker (starting it when it
  /// is not learning this version, e.g. after a cancel); the error when it cannot run.
  const Result<Apprenticeship>& Learned() const;
  /// What is learned for the current document now, without waiting (null while learning, after a
  /// cancel or when it failed).
  const Apprenticeship* Ready() const;
  /// True while the worker learns the current document; its progress (0–1) and stage.
  bool Learning() const;
  std::pair<double, std::string> LearningProgress() const;
  /// Stops the learning in progress (nothing is published; L or `learn` starts it again).
  void CancelLearning();
  /// Learns the current document again (after a cancel).
  void StartLearning();
  /// The thread the current document's published result was learned on (tests: not the caller's).
  std::thread::id LearningThread() const;
  /// The live flight: the step it is at and its states so far (empty before the learning is ready).
  int LiveStep() const { return live_ ? live_->t : 0; }
  const Flight* LiveFlightSoFar() const { return live_ ? &live_->flight : nullptr; }
  void SetView(View v) { view_ = v; }
  View view() const { return view_; }
  Status AddTeacherFlight(uint64_t seed);
  Status DeleteFlight(int i);
  Status SetManoeuvre(const std::string& id);
  Status BeginFlying();
  Status EndFlying(bool keep);
  /// The replay's step (100 per second; it loops over the target's length).
  void SetReplayStep(int t) { replay_t_ = static_cast<double>(t); }
  int ReplayStep() const { return static_cast<int>(replay_t_); }

 private:
  void Say(std::string text, bool error = false);
  void Commit(Doc before, std::string label, bool world, bool flights);
  bool Restore(bool undo);
  void ReplaceDocument(Doc doc);

  Doc doc_;
  UndoStack<Doc> undo_;
  DocumentVersions versions_;
  std::string path_, demos_path_, message_;
  bool message_error_ = false;
  /// One run of the apprenticeship loop, as the worker publishes it.
  struct LearnedDoc {
    uint64_t version = 0;
    Result<Apprenticeship> result = Error{"not learned"};
    std::thread::id thread;
  };
  /// The worker's progress: written on its thread, read on the UI thread.
  struct Progress {
    mutable std::mutex mutex;
    double fraction = 0.0;
    std::string stage = "waiting for the worker";
  };
  /// The controller in the loop: the receding iLQR flying the true simulator one step per 10 ms of
  /// the replay's clock, from the target's start with the airfield's test gusts (so it repeats
  /// the learned flight exactly).
  struct LiveFlight {
    std::shared_ptr<const LearnedDoc> of;
    Simulator sim;
    RecedingController controller;
    Flight flight;
    int t = 0;
  };
  bool Hosted() const { return static_cast<bool>(host().document_changed); }
  void RequestLearning() const;  // when the worker is not learning the current version
  void PollLearning() const;     // takes the newest published result
  const Apprenticeship* Capability() const;  // Ready() hosted, else the waited-for Learned()
  void AdvanceLive();            // the live flight up to the replay's step
  void DrawAligned(engine::DrawList* out, const Apprenticeship& a);  // session_draw.cpp

  mutable std::shared_ptr<const LearnedDoc> learned_;   // the newest published result (any version)
  mutable std::shared_ptr<Progress> progress_;
  mutable uint64_t requested_version_ = 0, request_id_ = 0;
  mutable bool cancelled_ = false;
  mutable Result<Apprenticeship> not_learned_ = Error{"not learned"};
  std::optional<LiveFlight> live_;
  View view_ = View::kAirfield;
  Mode mode_ = Mode::kReplay;
  double replay_t_ = 0.0;
  std::optional<Simulator> flying_;
  Flight recording_;
  Controls keys_controls_ = Controls::Zero();
  double accumulator_ = 0.0;
  HelicopterHumanControl human_;
  // last: destroyed first, cancelling and joining the job (which holds only its own copies)
  mutable engine::LatestWorker<LearnedDoc> worker_;
  CommandTable BuildCommandTable();
  mutable std::unique_ptr<CommandTable> commands_;  // built on first use (its handlers capture this)
};

}  // namespace apprentice::tasks::helicopter
