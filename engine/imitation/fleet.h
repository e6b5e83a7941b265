#pragma once
// A fleet of robots asking one person for help (docs/fleet.md): the user study of ThriftyDAgger
// (Hoque, Balakrishna, Novoseller, Wilcox, Brown, Goldberg 2021, CoRL, §5.3) as a workbench
// mode. N copies of one task's environment (default 3, up to 8) step in lockstep, one tick per
// step at the task's rate; every robot acts with the fleet's shared policy, and one person can
// control one robot at a time.
//
//   * robot-gated (ThriftyDAgger): each robot has its own ThriftySwitch (gating.h). A robot whose
//     state is novel (ensemble doubt > δ_h) or risky (Q_G < β_h) stops and asks for help; it joins
//     the queue and is idle until the person takes it. The person drives it until the switch's
//     hand-back holds (‖a_R − a_H‖² < δ_r and Q_G > β_r) or the person hands back.
//   * human-gated (HG-DAgger, Kelly et al. 2019): no robot asks; the person watches and takes over
//     whichever robot they judge needs it, and hands back when they choose.
// Every step the person drives joins the learner's data set (only intervention samples, as in
// both papers); the policy (a bootstrapped ensemble) and Q_G are retrained after an episode ends
// with new samples. Both conditions start from the same demonstrations and the same first fit,
// and robot r's episode e is Reset with the same seed in both. While the person controls no
// robot and is not on their way to one, they play the side task (MemoryGame).
//
// Time is simulated: a session of M minutes is M·60·rate ticks, however fast the machine runs.
//
// Thread contract: a FleetRunner, its gate and its person belong to one thread (the CLI's, or the
// workbench's fleet worker); the workbench reads snapshots (FleetRunner::Snapshot) it copies.

#include <cstdint>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "engine/imitation/dataset.h"
#include "engine/imitation/environment.h"
#include "engine/imitation/fleet_metrics.h"
#include "engine/imitation/policy.h"
#include "engine/result.h"

namespace apprentice::imitation {

enum class FleetCondition { kRobotGated, kHumanGated };
const char* ConditionName(FleetCondition c);  ///< "robot-gated", "human-gated"
Result<FleetCondition> ParseCondition(const std::string& text);

constexpr int kMaxFleetRobots = 8;

/// What a robot is doing this tick.
enum class RobotMode {
  kAuto,     ///< driving itself with the fleet's policy
  kWaiting,  ///< stopped, asking for help (robot-gated only): idle
  kHuman,    ///< the person drives it
};
const char* RobotModeName(RobotMode m);  ///< "auto", "waiting", "human"

/// What the person (and the workbench) sees of one robot.
struct RobotView {
  RobotMode mode = RobotMode::kAuto;
  Reason reason = Reason::kNone;  ///< why it waits / why the person drives (novel, risky, person)
  int waiting_since = -1;         ///< the tick its request began (−1: not waiting)
  int episode = 0;                ///< episodes begun by this robot (0-based index of the current one)
  int step = 0;                   ///< steps into the current episode
  /// Consecutive robot steps whose action differed from the expert's (human-gated only: what an
  /// attentive watcher would see as the robot going wrong; 0 in robot-gated sessions).
  int deviation_streak = 0;
  int successes = 0;              ///< episodes this robot ended at the goal
};

/// The fleet as the person sees it at the start of a tick.
struct FleetView {
  FleetCondition condition = FleetCondition::kRobotGated;
  int tick = 0;
  double steps_per_second = 10.0;
  std::vector<RobotView> robots;
  std::vector<int> queue;  ///< waiting robots in the order they asked (the first asked first)
  int controlled = -1;     ///< the robot the person drives, or −1
};

/// The person at the fleet: the simulated one (fleet_person.h) or the workbench's keyboard.
class FleetPerson {
 public:
  virtual ~FleetPerson() = default;
  /// Once per tick, before the robots step: the robot the person drives this tick, or −1 for
  /// none. Returning another robot than view.controlled (or −1) hands that one back first. The
  /// runner grants a robot-gated choice only for a waiting robot, a human-gated one for any robot.
  virtual int Control(const FleetView& view) = 0;
  /// The person's action for `robot`, which they control this tick; nullopt: no input this tick
  /// (the robot holds still, the time still counts as the person's).
  virtual std::optional<Action> Act(int robot, const Environment& env) = 0;
  /// After the robots stepped (the side task's clock).
  virtual void AfterTick(const FleetView& view) { (void)view; }
  /// The side task's score and moves so far (pairs found).
  virtual int SidePairs() const { return 0; }
  virtual int SideMoves() const { return 0; }
};

/// A robot-gated condition's gate, per robot. The default is ThriftyDAgger's (the fleet learner's
/// ensemble, Q_G and thresholds); tests give scripted ones.
class FleetGate {
 public:
  virtual ~FleetGate() = default;
  /// Robot `robot` begins an episode, or the person handed it back: robot mode.
  virtual void Reset(int robot) = 0;
  /// In robot mode, before the robot acts: Reason::kNone to go on, else why it asks for help.
  virtual Reason Check(int robot, const Eigen::VectorXd& observation, const Action& robot_action) = 0;
  /// After a step the person drove: true to hand control back to the robot.
  virtual bool HandBack(int robot, const Eigen::VectorXd& observation, const Action& robot_action,
                        const Action& human_action) = 0;
  /// An episode of the fleet ended (ThriftyDAgger re-derives its thresholds here).
  virtual void EpisodeEnded() {}
  /// The learner refitted (the gate re-reads what it uses).
  virtual void Refitted() {}
};

struct FleetOptions {
  FleetCondition condition = FleetCondition::kRobotGated;
  int robots = 3;                 ///< 1 … kMaxFleetRobots
  double minutes = 10.0;          ///< simulated session length
  double steps_per_second = 10.0; ///< ticks per simulated second
  uint64_t seed = 1;
  PolicySpec policy;              ///< members < 2 becomes 5 (the gate needs an ensemble)
  int demonstration_episodes = 3; ///< the expert's, before the session: D_0
  double target_rate = 0.01;      ///< ThriftyDAgger's α
  bool q_learning = true;         ///< train Q_G (else risk never gates)
  int q_steps = 300;              ///< gradient steps of Q_G's first fit (from scratch)
  /// Gradient steps of every later Q_G fit, continuing from the last weights (warm start); < 0:
  /// refit from scratch with q_steps every time (the previous schedule, 6× the cost).
  int q_refit_steps = 50;
  int evaluation_episodes = 5;    ///< autonomous roll-outs on fixed seeds after every fit
  int timeline_every = 0;         ///< ticks between timeline points (0: every simulated 10 s)
};

/// One robot's world and what the runner tracks of it.
struct FleetRobot;
class FleetLearner;

/// See the file comment.
class FleetRunner {
 public:
  /// `prototype` is cloned for every robot (and for the demonstrations and evaluations); the
  /// expert records D_0 and, in human-gated sessions, is what the watcher compares the robots
  /// with. `person` is not owned and must outlive the runner. `gate` null: ThriftyDAgger's.
  /// Fails with a clear message on bad options, an empty demonstration, or a failed first fit.
  static Result<std::unique_ptr<FleetRunner>> Make(const Environment& prototype, std::unique_ptr<Expert> expert,
                                                   FleetPerson* person, const FleetOptions& options,
                                                   std::unique_ptr<FleetGate> gate = nullptr);
  ~FleetRunner();

  /// One lockstep tick: the person's choice, every robot's step, the side task, a refit when
  /// an episode ended with new samples. Nothing after Done().
  Status Tick();
  /// Ticks until Done() or a stop request.
  Status Run(std::stop_token stop = {});
  bool Done() const;
  int tick() const { return tick_; }
  int total_ticks() const { return total_ticks_; }

  const FleetOptions& options() const { return options_; }
  FleetView View() const;
  const Environment& environment(int robot) const;
  /// A digest of every robot's state, mode and the learner's data size (lockstep determinism).
  uint64_t Digest() const;
  /// The metrics so far (final once Done()).
  FleetMetrics Metrics() const;
  const Dataset& dataset() const;

 private:
  FleetRunner();
  Status Start(const Environment& prototype);
  void Grant(int desired);
  void HandBack();
  Status StepRobot(int i);
  Status EndEpisode(int i, const StepOutcome& outcome);
  Status Refit();
  void RecordTimeline();
  uint64_t EpisodeSeed(int robot, int episode) const;

  FleetOptions options_;
  std::unique_ptr<Expert> expert_;
  FleetPerson* person_ = nullptr;
  std::unique_ptr<FleetLearner> learner_;
  std::unique_ptr<FleetGate> gate_;
  std::vector<std::unique_ptr<FleetRobot>> robots_;
  std::vector<int> queue_;
  int controlled_ = -1;
  int tick_ = 0, total_ticks_ = 0;
  bool refit_due_ = false;
  FleetMetrics metrics_;
};

}  // namespace apprentice::imitation
