#pragma once
// What imitation learning needs from a task (docs/architecture.md, "Capabilities a task offers"): an
// Environment to roll a policy out in, an Expert to ask state by state, and the HumanControl that
// turns a person's keys into the environment's actions (to demonstrate, to take over as in
// HG-DAgger, or to answer a robot's request for help as in ThriftyDAgger). Behavioural cloning,
// DAgger and its human- and robot-gated variants are written against these alone.
//
// Thread contract: an Environment, an Expert and a HumanControl are not thread safe; a learner
// thread owns the ones it was given (Clone gives each rollout worker its own environment).

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/draw_list.h"
#include "engine/input.h"
#include "engine/result.h"

namespace apprentice::imitation {

/// The actions an environment takes: `discrete` > 0 for a finite set (index 0 … discrete−1, named
/// by `names`), else a continuous vector of `low.size()` components in [low, high].
struct ActionSpace {
  int discrete = 0;
  std::vector<std::string> names;  ///< discrete actions ("east", …) or continuous components
  Eigen::VectorXd low, high;       ///< continuous only
  bool Discrete() const { return discrete > 0; }
  int Dimensions() const { return Discrete() ? 1 : static_cast<int>(low.size()); }
};

/// One action: `index` for a discrete space, `value` for a continuous one.
struct Action {
  int index = -1;
  Eigen::VectorXd value;
  bool operator==(const Action& o) const { return index == o.index && value == o.value; }
};

/// What one step did.
struct StepOutcome {
  bool done = false;       ///< the episode ended (goal reached, time up, or a fatal event)
  bool success = false;    ///< it ended at the goal
  bool collision = false;  ///< this step hit something (counted, not necessarily fatal)
};

/// A world a policy acts in, one step at a time.
class Environment {
 public:
  virtual ~Environment() = default;
  virtual const ActionSpace& Actions() const = 0;
  /// Names of the observation's components (its size is the names' count).
  virtual const std::vector<std::string>& ObservationNames() const = 0;
  /// Starts an episode; the same seed gives the same episode.
  virtual void Reset(uint64_t seed) = 0;
  /// What the policy sees now (the task's features or sensor readings, e.g. range rays).
  virtual Eigen::VectorXd Observe() const = 0;
  /// Applies `action` (out-of-range actions are clamped or refused by the task, never UB).
  virtual StepOutcome Step(const Action& action) = 0;
  /// An independent copy in the same state.
  virtual std::unique_ptr<Environment> Clone() const = 0;
  /// Steps after which an episode is cut off.
  virtual int MaxSteps() const = 0;
  /// A digest of the full state (seeded rollouts must repeat exactly: the conformance suite).
  virtual uint64_t StateDigest() const = 0;
  /// Draws the current state (the robot, where it is) in world coordinates.
  virtual void Draw(engine::DrawList* out) const = 0;
};

/// The task's algorithmic supervisor: its optimal behaviour under the true (or a style's) weights,
/// asked in the state the environment is in now.
class Expert {
 public:
  virtual ~Expert() = default;
  virtual Result<Action> Act(const Environment& env) = 0;
};

/// How a person's keys become actions.
class HumanControl {
 public:
  virtual ~HumanControl() = default;
  /// The action the held and pressed keys ask for, or nullopt when they ask for none this step.
  virtual std::optional<Action> FromKeys(const engine::KeyInput& keys, const Environment& env) const = 0;
  /// Rows of the keyboard help: {"← ↑ → ↓", "move"}, …
  virtual std::vector<std::pair<std::string, std::string>> KeyHelp() const = 0;
};

/// Rolls `env` out from Reset(seed) with `policy` for at most MaxSteps() steps and returns the
/// digest of every state visited, in order (the conformance suite compares two such rollouts).
template <typename Policy>
std::vector<uint64_t> RolloutDigests(Environment& env, uint64_t seed, Policy&& policy) {
  env.Reset(seed);
  std::vector<uint64_t> digests{env.StateDigest()};
  for (int t = 0; t < env.MaxSteps(); ++t) {
    const StepOutcome outcome = env.Step(policy(env));
    digests.push_back(env.StateDigest());
    if (outcome.done) break;
  }
  return digests;
}

}  // namespace apprentice::imitation
