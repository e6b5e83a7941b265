#pragma once
// The highway's imitation capabilities (engine/imitation/environment.h):
//   * HighwayEnvironment: the continuous simulator (sim.h) on a road's traffic; 5 discrete actions
//     (steer to lane 0..4, named by the lanes); observation: the 15 features φ(s), then the ego's
//     lateral index p/16 and, per traffic lane, the car of the window as (d + 8)/13 ∈ [0, 1) or 1
//     when there is none; Reset(seed) starts the traffic of that seed; an episode is the road's
//     demonstration length (1,200 steps); a step that hits a new car reports `collision` (never
//     done: collisions are counted, not fatal); an action index out of range is refused (nothing
//     changes). StateDigest: the simulator's (Simulator::Digest), the done flag and the off-road
//     count. Success (docs/imitation.md, "The highway's success"): the episode ran its full length
//     without hitting a car and without a step in an off-road lane (0 or 4) — a clean drive; the
//     last step reports it. Position (the distribution-shift picture): the
//     road scrolls with the ego, so a state is placed where the MDP's state is: x the ego's lateral
//     metres, y where the closest car of the ego's lane in the tracked window is (d·L m, ego at 0,
//     ahead up; dots on the ego car are collisions; cars more than kPlacedBehind behind are drawn
//     at that edge of the scene), or kClearLaneRow when no car of its lane is in the window (the
//     off-road lanes always).
//   * HighwayExpert: the optimal policy of a style's weights (StyleWeights) on the discretised MDP
//     (TabularPlanner, policy iteration; ties to the lowest action), asked in the simulator's
//     discretised state.
//   * HighwayHumanControl: ← and → pressed this frame move the target lane one lane left or right
//     (off-road lanes included); no arrow pressed: nullopt (the car keeps its target lane).
// Thread contract: the interfaces' (one thread each; Clone for more).

#include <memory>

#include "engine/imitation/placed.h"
#include "engine/mdp.h"
#include "engine/policy.h"
#include "tasks/highway/road.h"

namespace apprentice::tasks::highway {

class HighwayEnvironment final : public imitation::PlacedEnvironment {
 public:
  /// Position's rows (m along the road, ego at 0): a clear lane (past the window's end at 15 m),
  /// and the lowest place drawn (the scene shows 24 m behind the ego: session_draw.cpp).
  static constexpr double kClearLaneRow = 25.0, kPlacedBehind = -22.0;
  HighwayEnvironment(const TrafficSettings& traffic, int max_steps);
  const imitation::ActionSpace& Actions() const override;
  const std::vector<std::string>& ObservationNames() const override;
  void Reset(uint64_t seed) override;
  Eigen::VectorXd Observe() const override;
  imitation::StepOutcome Step(const imitation::Action& action) override;
  std::unique_ptr<imitation::Environment> Clone() const override { return std::make_unique<HighwayEnvironment>(*this); }
  int MaxSteps() const override { return max_steps_; }
  uint64_t StateDigest() const override;
  void Draw(engine::DrawList* out) const override;
  Eigen::Vector2d Position() const override;
  const Simulator& sim() const { return sim_; }
  /// Steps of this episode that ended in an off-road lane.
  int offroad_steps() const { return offroad_steps_; }

 private:
  TrafficSettings traffic_;
  int max_steps_;
  Simulator sim_;
  int offroad_steps_ = 0;
  bool done_ = false;
};

class HighwayExpert final : public imitation::Expert {
 public:
  /// Solves `mdp` under `weights` (15 entries); fails when the planner does.
  static Result<std::unique_ptr<HighwayExpert>> Make(const engine::TabularMdp& mdp, const Eigen::VectorXd& weights);
  /// Fails unless `env` is a HighwayEnvironment.
  Result<imitation::Action> Act(const imitation::Environment& env) override;
  const engine::Policy& policy() const { return *policy_; }

 private:
  explicit HighwayExpert(std::shared_ptr<const engine::Policy> p) : policy_(std::move(p)) {}
  std::shared_ptr<const engine::Policy> policy_;
};

class HighwayHumanControl final : public imitation::HumanControl {
 public:
  std::optional<imitation::Action> FromKeys(const engine::KeyInput& keys, const imitation::Environment& env) const override;
  std::vector<std::pair<std::string, std::string>> KeyHelp() const override;
};

/// The target lane after the arrows pressed in `keys` (← −1, → +1, clamped to 0..4), or nullopt.
std::optional<int> TargetFromKeys(const engine::KeyInput& keys, int target);

}  // namespace apprentice::tasks::highway
