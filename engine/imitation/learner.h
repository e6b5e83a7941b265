#pragma once
// Imitation learners as the workbench runs them (docs/imitation.md): behavioural cloning, DAgger,
// HG-DAgger, EnsembleDAgger, SafeDAgger and ThriftyDAgger are learners::Learner (one Step() is one
// iteration: roll-outs, labels, retraining; its IterationRecord is what the timeline and Teach
// mode show), and they also publish a LiveFrame after every environment step, so the workbench can
// draw the robot driving, who is in control and the gauges while the learner thread runs.
//
// The person is a Person: the workbench's keyboard (Space takes over and hands back, the task's
// HumanControl turns the other keys into actions) or a scripted person in tests and batch runs.
//
// Thread contract: the learner and everything in its ImitationProblem live on the learner thread;
// Live() and LatestDataset() may be called from any thread (one short lock); a Person's methods
// are called on the learner thread, so a keyboard Person guards what the UI thread writes.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/draw_list.h"
#include "engine/imitation/dataset.h"
#include "engine/imitation/environment.h"
#include "engine/imitation/policy.h"
#include "engine/learners/learner.h"

namespace apprentice::imitation {

/// A person who can take over and be asked for help.
class Person {
 public:
  virtual ~Person() = default;
  /// True while the person wants control (the takeover key toggles it). Asked once per step.
  virtual bool WantsControl(const Environment& env) = 0;
  /// The person's action while in control; nullopt: no key held (the environment's no-op or the
  /// last action, as the task's HumanControl decides).
  virtual std::optional<Action> Act(const Environment& env) = 0;
  /// The robot asks for help (`reason` novel / risky / unsafe / discrepancy), or the request
  /// ends (`asking` false). A keyboard person shows a banner; a scripted one takes over.
  virtual void HelpRequested(bool asking, Reason reason) { (void)asking; (void)reason; }
  /// Whether the person answers requests by taking over (scripted persons: per their script).
  virtual bool Answers() const { return true; }
  /// An episode starts (`env` just reset). A scripted person restarts its script.
  virtual void NewEpisode(const Environment& env) { (void)env; }
  /// After each step: what was applied and by whom (`env` already stepped). A scripted person
  /// watches the robot with it (engine/imitation/scripted_person.h); a keyboard person ignores it.
  virtual void Saw(const Environment& env, const Action& applied, Actor actor) { (void)env, (void)applied, (void)actor; }
};

/// What an imitation learner is built from. The host (a task's BuildRun, the CLI) fills it.
struct ImitationProblem {
  std::unique_ptr<Environment> environment;  ///< the learner's own (Clone for roll-out workers)
  std::unique_ptr<Expert> expert;            ///< null: no algorithmic supervisor (person only)
  Person* person = nullptr;                  ///< null: nobody at the keyboard
  const HumanControl* human = nullptr;       ///< the task's keys → actions (may be null)
  Dataset demonstrations;                    ///< BC's data and everyone's initial D
  PolicySpec policy;                         ///< what to train (ensembles for the gated ones)
  uint64_t seed = 1;
  /// Environment steps per second while someone watches (0: as fast as the machine goes). A
  /// person in control always runs at this rate (default 10 Hz when 0).
  double steps_per_second = 0.0;
};

/// One point of the gauges' time series (one environment step).
struct GaugeSample {
  int episode = 0;
  int step = 0;
  Actor actor = Actor::kRobot;
  Reason reason = Reason::kNone;
  double novelty = 0.0;      ///< ensemble doubt (NaN when the learner has no ensemble)
  double risk = 0.0;         ///< 1 − Q_G(o, a_R) (NaN when the learner has no Q)
  double discrepancy = 0.0;  ///< ‖a_R − a_H‖² where a supervisor's action is known, else NaN
  double novelty_threshold = 0.0;  ///< δ_h / χ (NaN when none)
  double risk_threshold = 0.0;     ///< 1 − β_h (NaN when none)
};

/// One state visited, where it was (PlacedEnvironment::Position) and who acted there.
struct Visit {
  Eigen::Vector2f position = Eigen::Vector2f::Zero();
  Actor actor = Actor::kRobot;
};
/// Visits in chunks that never change once shared: frames share the sealed ones, so publishing
/// a frame copies at most one open chunk, however many states were visited.
using VisitChunks = std::vector<std::shared_ptr<const std::vector<Visit>>>;

/// What the workbench draws while an imitation learner runs. Immutable once published.
struct LiveFrame {
  int iteration = 0;
  int episode = 0;
  int step = 0;
  Actor actor = Actor::kRobot;  ///< who is in control now
  Reason reason = Reason::kNone;
  bool asking_for_help = false; ///< the robot requests help now (banner, flashing frame)
  engine::DrawList scene;       ///< the environment now (Environment::Draw), world coordinates
  std::vector<GaugeSample> gauges;  ///< the recent steps, oldest first (bounded)
  int dataset_size = 0;
  int interventions_novel = 0, interventions_risky = 0, interventions_person = 0, interventions_other = 0;
  int autonomous_steps = 0, supervised_steps = 0;  ///< for the intervention rate against α
  double target_rate = 0.0;     ///< α (0: none)
  double loss = 0.0;            ///< the policy's last training loss
  std::string status;           ///< one line: "episode 3, step 120: robot (novelty 0.02 < 0.05)"
  /// The distribution-shift picture, live: the placed states of the initial demonstrations and of
  /// every step of the training roll-outs so far (whoever acted, recorded in D or not; not the
  /// evaluation roll-outs), oldest first; at most RolloutCore::kVisitCapacity (oldest dropped).
  VisitChunks visits;
};

/// Every imitation learner is also a learners::Learner (Name, Step, Done, History, Learned).
class ImitationLearner : public learners::Learner {
 public:
  /// The newest live frame (never null after construction).
  virtual std::shared_ptr<const LiveFrame> Live() const = 0;
  /// A copy of the aggregate data set D so far (the distribution-shift picture, File ▸ Save).
  virtual std::shared_ptr<const Dataset> LatestDataset() const = 0;
  /// The policy the learner returns now (DAgger: the best by validation), null before the first
  /// fit. Shared read-only.
  virtual std::shared_ptr<const Policy> LearnedPolicy() const = 0;
};

}  // namespace apprentice::imitation
