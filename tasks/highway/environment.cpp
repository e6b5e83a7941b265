#include "tasks/highway/environment.h"

#include <algorithm>
#include <cmath>

#include "engine/learners/tabular_planner.h"
#include "tasks/highway/mdp.h"

namespace apprentice::tasks::highway {

namespace {
const imitation::ActionSpace& Space() {
  static const imitation::ActionSpace kSpace{kNumActions, {LaneNames().begin(), LaneNames().end()}, {}, {}};
  return kSpace;
}
}  // namespace

HighwayEnvironment::HighwayEnvironment(const TrafficSettings& traffic, int max_steps)
    : traffic_(traffic), max_steps_(max_steps), sim_(traffic, 0) {}

const imitation::ActionSpace& HighwayEnvironment::Actions() const { return Space(); }

const std::vector<std::string>& HighwayEnvironment::ObservationNames() const {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> n = FeatureNames();
    n.push_back("lateral");
    for (int l = 1; l <= kNumTrafficLanes; ++l) n.push_back("car in " + LaneNames()[static_cast<size_t>(l)]);
    return n;
  }();
  return kNames;
}

void HighwayEnvironment::Reset(uint64_t seed) {
  sim_ = Simulator(traffic_, seed);
  offroad_steps_ = 0;
  done_ = false;
}

Eigen::VectorXd HighwayEnvironment::Observe() const {
  const DiscreteState s = sim_.Discretise();
  Eigen::VectorXd obs(kNumFeatures + 1 + kNumTrafficLanes);
  obs.head(kNumFeatures) = Features(s);
  obs[kNumFeatures] = static_cast<double>(s.lateral) / (kLateralPositions - 1);
  for (int l = 0; l < kNumTrafficLanes; ++l) obs[kNumFeatures + 1 + l] = 1.0;
  for (const Car& c : sim_.cars()) {
    const double d = sim_.Distance(c);
    if (d >= kWindowBehind && d < kWindowAhead)
      obs[kNumFeatures + c.lane] = (d - kWindowBehind) / (kWindowAhead - kWindowBehind);
  }
  return obs;
}

imitation::StepOutcome HighwayEnvironment::Step(const imitation::Action& action) {
  imitation::StepOutcome out;
  if (done_) return {true, false, false};
  if (action.index < 0 || action.index >= kNumActions) return out;  // refused
  const int before = sim_.collisions();
  sim_.Step(action.index);
  out.collision = sim_.collisions() > before;
  if (sim_.lane() == 0 || sim_.lane() == kNumLanes - 1) ++offroad_steps_;
  done_ = sim_.steps() >= max_steps_;
  out.done = done_;
  // a clean drive: full length, no car hit, never off the road (environment.h)
  out.success = done_ && sim_.collisions() == 0 && offroad_steps_ == 0;
  return out;
}

uint64_t HighwayEnvironment::StateDigest() const {
  return (sim_.Digest() * 31 + static_cast<uint64_t>(offroad_steps_)) * 31 + (done_ ? 1 : 0);
}

Eigen::Vector2d HighwayEnvironment::Position() const {
  // the road scrolls with the ego, so a state is placed by what the MDP sees of it (environment.h):
  // across, the ego's lateral place; along, the closest car of its lane in the tracked window
  double along = kClearLaneRow;
  double nearest = 1e9;
  for (const Car& c : sim_.cars()) {
    const double d = sim_.Distance(c);
    if (c.lane == sim_.lane() && d >= kWindowBehind && d < kWindowAhead && std::abs(d) < nearest)
      nearest = std::abs(d), along = std::max(kPlacedBehind, d * kCarLength);
  }
  return Eigen::Vector2d(sim_.ego_y(), along);
}

void HighwayEnvironment::Draw(engine::DrawList* out) const {
  // the ego car at its lateral position, the road's frame (x lateral, y along the road; ego at 0)
  const float x = static_cast<float>(sim_.ego_y()), w = static_cast<float>(kCarWidth / 2), l = static_cast<float>(kCarLength / 2);
  out->polygons.push_back(engine::Polygon{{{x - w, -l}, {x + w, -l}, {x + w, l}, {x - w, l}}, engine::PackRgba(55, 55, 65, 150), engine::PackRgba(255, 255, 255), 1.5f});  // dark: not an actor's colour; see-through: the dots of collisions lie under it
}

Result<std::unique_ptr<HighwayExpert>> HighwayExpert::Make(const engine::TabularMdp& mdp, const Eigen::VectorXd& weights) {
  learners::TabularPlanner planner(mdp);
  Result<learners::BestResponse> best = planner.Solve(weights, std::stop_token{});
  if (!best) return Error{"the highway expert's plan failed: " + best.error().message};
  return std::unique_ptr<HighwayExpert>(new HighwayExpert(best->policy));
}

Result<imitation::Action> HighwayExpert::Act(const imitation::Environment& env) {
  const auto* h = dynamic_cast<const HighwayEnvironment*>(&env);
  if (!h) return Error{"the highway expert acts in a highway environment only"};
  return imitation::Action{policy_->Action(StateIndex(h->sim().Discretise())), {}};
}

std::optional<int> TargetFromKeys(const engine::KeyInput& keys, int target) {
  int delta = 0;
  if (keys.Pressed(engine::keys::kLeft) || keys.Pressed('A')) --delta;
  if (keys.Pressed(engine::keys::kRight) || keys.Pressed('D')) ++delta;
  if (delta == 0) return std::nullopt;
  return std::clamp(target + delta, 0, kNumLanes - 1);
}

std::optional<imitation::Action> HighwayHumanControl::FromKeys(const engine::KeyInput& keys,
                                                               const imitation::Environment& env) const {
  const auto* h = dynamic_cast<const HighwayEnvironment*>(&env);
  const int target = h ? h->sim().target() : 2;
  const std::optional<int> next = TargetFromKeys(keys, target);
  if (!next) return std::nullopt;
  return imitation::Action{*next, {}};
}

std::vector<std::pair<std::string, std::string>> HighwayHumanControl::KeyHelp() const {
  return {{"\u2190 / A", "target one lane left (off-road left included)"},
          {"\u2192 / D", "target one lane right (off-road right included)"}};
}

}  // namespace apprentice::tasks::highway
