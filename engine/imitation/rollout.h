#pragma once
// The roll-out core every imitation learner shares (docs/imitation.md, "Learners"): one episode
// at a time in the problem's Environment, a gate deciding at each step who acts (the robot, the
// expert, the person) and whether the step joins the data set, the labels (the person's action,
// or the expert's asked on demand and counted), the robot's requests for help (Person::
// HelpRequested; answered by the person when Person::Answers(), else by the Expert, else by
// nobody: the robot goes on), pacing at steps_per_second with a sleep that a stop request ends,
// and a LiveFrame published after every step under a mutex (learner.h).
//
// Thread contract: the learner thread calls everything except Live(), which any thread may call.

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "engine/imitation/dataset.h"
#include "engine/imitation/environment.h"
#include "engine/imitation/learner.h"
#include "engine/imitation/policy.h"

namespace apprentice::imitation {

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

/// What a gate sees at one step. ExpertAction asks the expert once per step (cached, counted).
class StepState {
 public:
  int episode = 0;
  int step = 0;
  const Environment* env = nullptr;
  Eigen::VectorXd observation;
  std::optional<Action> robot;  ///< the robot policy's action (nullopt before the first fit)
  Actor previous = Actor::kRobot;  ///< who acted at the previous step of this episode
  /// The expert's action here; an Error when there is no expert or it fails.
  Result<Action> ExpertAction();
  bool HasExpert() const { return expert_ != nullptr; }
  bool ExpertAsked() const { return expert_action_.has_value(); }
  /// Whether a request for help now would be answered by the person (else by the expert).
  bool PersonAnswers() const { return person_ && person_->Answers(); }
  bool HasPerson() const { return person_ != nullptr; }
  /// The person's action here (Person::Act, asked once per step; nullopt: no key held).
  std::optional<Action> PersonAction();

 private:
  friend class RolloutCore;
  Expert* expert_ = nullptr;
  Person* person_ = nullptr;
  std::optional<Result<Action>> expert_action_;
  std::optional<std::optional<Action>> person_action_;
  int* queries_ = nullptr;
};

/// A gate's verdict for one step.
struct GateDecision {
  Actor actor = Actor::kRobot;  ///< who acts (ignored when `help`: the core picks the helper)
  Reason reason = Reason::kNone;
  bool help = false;    ///< the robot asks for help (reason: why)
  bool record = false;  ///< (o, label) joins this iteration's data; the label is the person's
                        ///< action when the person acts, else the expert's
  double novelty = kNoValue, risk = kNoValue, discrepancy = kNoValue;
  double novelty_threshold = kNoValue, risk_threshold = kNoValue;
};

using Gate = std::function<Result<GateDecision>(StepState& state)>;

/// One step as it happened.
struct StepRecord {
  Eigen::VectorXd observation;
  Action applied;
  Actor actor = Actor::kRobot;
  Reason reason = Reason::kNone;
  StepOutcome outcome;
  GateDecision decision;
};

/// One episode as it happened, with the samples it contributes.
struct EpisodeResult {
  std::vector<StepRecord> steps;
  Eigen::VectorXd final_observation;
  Dataset samples;  ///< the recorded steps, labelled
  bool success = false;
  int collisions = 0;
  int interventions = 0;  ///< switches from the robot to someone else by a gate reason
};

/// See the file comment.
class RolloutCore {
 public:
  static constexpr int kGaugeCapacity = 600;
  /// Visits kept for the picture (LiveFrame::visits), in chunks of kVisitChunk.
  static constexpr size_t kVisitCapacity = 200000, kVisitChunk = 512;

  /// `problem` must outlive the core; its environment is the one rolled out.
  explicit RolloutCore(ImitationProblem& problem);

  /// One episode from Reset(seed) for at most MaxSteps() steps; `robot` may be null (the gate
  /// must not choose the robot then). `publish` false: no LiveFrame and no pacing (evaluation
  /// roll-outs). Fails when the expert fails where it was needed, or on a stop request (the
  /// frame says "stopped").
  Result<EpisodeResult> RunEpisode(uint64_t seed, int episode, const Policy* robot, const Gate& gate,
                                   std::stop_token stop, bool publish = true);

  /// Counters the learner keeps across episodes and iterations (the frame shows them).
  LiveFrame& Counters() { return counters_; }
  /// Publishes the counters with the last scene (after a retrain: loss, dataset size).
  void PublishCounters(const std::string& status);
  std::shared_ptr<const LiveFrame> Live() const;
  /// Adds `data`'s placed samples to the visits (the initial demonstrations); published with the
  /// next frame.
  void AddVisits(const Dataset& data);
  /// Expert actions asked for so far (labels and gate queries).
  int ExpertQueries() const { return expert_queries_; }

 private:
  void Publish(const std::string& status);
  void AddVisit(const Eigen::Vector2d& position, Actor actor);
  bool Pace(std::stop_token stop, bool person);

  ImitationProblem& problem_;
  LiveFrame counters_;  // the fields the learner and the core keep; copied into each frame
  std::vector<GaugeSample> gauges_;  // ring buffer, oldest first after Publish's rotation
  size_t gauge_next_ = 0;
  engine::DrawList scene_;
  VisitChunks visit_chunks_;       // sealed, shared with the frames
  std::vector<Visit> open_visits_;  // the chunk being filled (copied into each frame)
  size_t visit_count_ = 0;          // in the sealed chunks
  int expert_queries_ = 0;
  mutable std::mutex live_mutex_;
  std::shared_ptr<const LiveFrame> live_;
};

/// A short status phrase for one step ("robot", "expert (mixture)", "person (novel)").
std::string ControlPhrase(Actor actor, Reason reason);

}  // namespace apprentice::imitation
