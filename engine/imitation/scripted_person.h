#pragma once
// A person for tests and batch runs (docs/imitation.md, "Learners"): it acts with the task's
// Expert and takes over by script —
//   * in given step windows of every episode ([first, last), counted from the episode's start);
//   * when the robot asks for help (Answers() true: it takes over for as long as it is asked);
//   * by its own risk rule: after `patience` consecutive robot steps whose action is farther than
//     `deviation` (‖a_robot − a_expert‖², ActionVector terms) from what the expert would have
//     done, it holds control for `hold` steps (a watcher who grabs the wheel when the car
//     drifts; HG-DAgger's human gate, Kelly et al. 2019).
// Thread contract: Person's (learner thread only).

#include <memory>
#include <utility>
#include <vector>

#include "engine/imitation/learner.h"

namespace apprentice::imitation {

struct PersonScript {
  std::vector<std::pair<int, int>> windows;  ///< steps [first, last) it wants control
  bool answers = true;                       ///< answers the robot's requests for help
  double deviation = -1.0;                   ///< < 0: no risk rule
  int patience = 1;
  int hold = 10;
};

class ScriptedPerson final : public Person {
 public:
  ScriptedPerson(std::unique_ptr<Expert> expert, PersonScript script)
      : expert_(std::move(expert)), script_(std::move(script)) {}

  bool WantsControl(const Environment& env) override;
  std::optional<Action> Act(const Environment& env) override;
  void HelpRequested(bool asking, Reason reason) override;
  bool Answers() const override { return script_.answers; }
  void NewEpisode(const Environment& env) override;
  void Saw(const Environment& env, const Action& applied, Actor actor) override;

  /// Takeovers it started by itself (windows or the risk rule) and requests it was sent.
  int takeovers() const { return takeovers_; }
  int requests() const { return requests_; }

 private:
  std::unique_ptr<Expert> expert_;
  PersonScript script_;
  int step_ = 0;
  int holding_ = 0;
  int deviations_ = 0;
  bool in_control_ = false;
  std::optional<Action> expected_;  // the expert's action in the state the robot acts in now
  int takeovers_ = 0, requests_ = 0;
};

}  // namespace apprentice::imitation
