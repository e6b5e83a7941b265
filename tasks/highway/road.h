#pragma once
// The highway's document: a road (its traffic settings and the seeds of the traffic a
// demonstration is driven in and of the unseen traffic a learned driver is tested in) and its
// demonstrations (who drove, in which traffic, and the action of every 0.1 s step). States are not
// saved: driving the actions again in the same traffic gives them back exactly (the simulator is
// deterministic for a seed). docs/file-formats.md, "Highway files".
// Thread contract: values; the functions are pure.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/json_io.h"
#include "engine/result.h"
#include "engine/trajectory.h"
#include "tasks/highway/sim.h"

namespace apprentice::tasks::highway {

inline constexpr const char* kRoadFormat = "apprentice.highway-road";
inline constexpr int kRoadVersion = 1;
inline constexpr const char* kDemosFormat = "apprentice.highway-demonstrations";
inline constexpr int kDemosVersion = 1;

struct Road {
  std::string name = "training";
  std::string description;
  TrafficSettings traffic;
  uint64_t training_seed = 1;  ///< the traffic demonstrations are driven in
  uint64_t test_seed = 2;      ///< unseen traffic for the learned driver
  int demo_steps = kDefaultSteps;  ///< length of a new demonstration (samples at 10 Hz)
  bool operator==(const Road&) const = default;
  Status Validate() const;
};

/// One demonstration: `driver` is a style (drivers.h) or "keyboard".
struct Demonstration {
  std::string driver;
  uint64_t seed = 1;
  TrafficSettings traffic;
  std::vector<int> actions;  ///< target lane of each step; samples = actions.size()
  bool operator==(const Demonstration&) const = default;
};

/// What driving a demonstration's actions again gives: the discretised state before each action
/// (as many as actions), the collisions counted.
struct DrivenDemonstration {
  std::vector<DiscreteState> states;
  int collisions = 0;
};
DrivenDemonstration Drive(const Demonstration& demo);

/// `steps` steps of `driver(sim)` from seed `seed`: a demonstration of `name`.
Demonstration Record(const std::string& name, const TrafficSettings& traffic, uint64_t seed, int steps,
                     const std::function<int(const Simulator&)>& driver);
/// A style's scripted demonstration on the road's training traffic (fails on an unknown style).
Result<Demonstration> RecordStyle(const std::string& style, const Road& road);

/// The MDP trajectory of a demonstration (states: StateIndex, actions as driven).
engine::Trajectory TrajectoryOf(const Demonstration& demo);
/// μ̂ = (1−γ) Σ_t γ^t φ(s_t) over the demonstrations' samples (Abbeel & Ng eq. 5, scaled), mean
/// over demonstrations; zero for none.
Eigen::VectorXd EmpiricalMu(const std::vector<Demonstration>& demos);

engine::Json RoadToJson(const Road& road);
Road RoadFromJson(const engine::JsonCursor& root);  ///< throws engine::JsonFormatError
Result<Road> LoadRoad(const std::string& path);
Status SaveRoad(const std::string& path, const Road& road);

engine::Json DemosToJson(const std::vector<Demonstration>& demos, const std::string& road_name);
std::vector<Demonstration> DemosFromJson(const engine::JsonCursor& root);
Result<std::vector<Demonstration>> LoadDemonstrations(const std::string& path);
Status SaveDemonstrations(const std::string& path, const std::vector<Demonstration>& demos, const std::string& road_name);

}  // namespace apprentice::tasks::highway
