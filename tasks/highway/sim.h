#pragma once
// The highway of Abbeel & Ng 2004 (§5.2, "Car driving simulation"): three lanes and a shoulder
// ("off-road") on each side, the ego car at a fixed 25 m/s, slower traffic at seeded speeds and
// spacings, 10 Hz, five actions (steer to one of the five lanes). Collisions are counted, never
// fatal: the cars pass through each other. docs/highway.md states every convention below.
//
// Lanes, left to right: 0 off-road left, 1 left, 2 middle, 3 right, 4 off-road right. Traffic
// drives in lanes 1–3 only. Every car in one lane drives at that lane's speed (drawn once per
// episode), so the spacings drawn at spawn time never change.
//
// Lateral motion is on a grid of quarter lanes: the ego's lateral index p ∈ 0..16 (lane l's
// centre is p = 4l) moves one quarter lane (0.9 m) per step toward the target lane's centre, so a
// lane change takes 4 steps (0.4 s) and the discretised MDP (mdp.h) is exact laterally. The car's
// drawn heading follows the lateral speed through a first-order filter (smooth steering).
//
// Longitudinal distances are in car lengths (5 m): d = (x_car − x_ego)/L, positive ahead.
// Distance features (features.h) bin the closest car of the ego's lane:
//   bin 0 (collision): −1 ≤ d < 1 (the cars overlap);
//   bin k = 1, 2 (ahead): k ≤ d < k+1;  bin k = −1 … −7 (behind): k−1 ≤ d < k.
// The simulator also tracks every car in the window −8 ≤ d < 3 (the MDP's cells); spacings are
// more than 11 car lengths, so at most one car per lane is in it.
//
// Thread contract: a value; not thread safe.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/result.h"
#include "engine/rng.h"

namespace apprentice::tasks::highway {

inline constexpr int kNumLanes = 5;        ///< 0 off-road left … 4 off-road right
inline constexpr int kNumTrafficLanes = 3; ///< lanes 1, 2, 3
inline constexpr int kNumActions = 5;      ///< action a = steer to lane a
inline constexpr int kQuarters = 4;        ///< lateral steps per lane
inline constexpr int kLateralPositions = kQuarters * (kNumLanes - 1) + 1;  ///< p = 0..16
inline constexpr double kLaneWidth = 3.6;  ///< m
inline constexpr double kCarLength = 5.0;  ///< m; the unit of the distance features
inline constexpr double kCarWidth = 1.9;   ///< m
inline constexpr double kEgoSpeed = 25.0;  ///< m/s
inline constexpr double kDt = 0.1;         ///< s (10 Hz)
inline constexpr int kWindowBehind = -8;   ///< first cell of the tracked window (car lengths)
inline constexpr int kWindowAhead = 3;     ///< the window ends at d < 3 (the features' last bin)
inline constexpr int kNoCar = -100;        ///< a lane with no car in the window
inline constexpr int kDefaultSteps = 1200; ///< 2 minutes at 10 Hz

/// "off-road left", "left", "middle", "right", "off-road right".
const std::array<std::string, kNumLanes>& LaneNames();
/// The lane of lateral index p: the lane whose span holds the car's centre, floor((p + 2)/4).
constexpr int LaneOfLateral(int p) { return (p + 2) / kQuarters; }
/// The lateral index one step later under action `target` (one quarter toward 4·target).
constexpr int NextLateral(int p, int target) {
  const int goal = kQuarters * target;
  return p < goal ? p + 1 : p > goal ? p - 1 : p;
}
/// The cell of distance d (car lengths): floor(d) in the window, else kNoCar.
int CellOfDistance(double d);

/// The traffic an episode draws from (a road's settings). Thread contract: a value.
struct TrafficSettings {
  /// Each traffic lane's speed is uniform in [speed_lo, speed_hi] m/s (left, middle, right).
  std::array<double, kNumTrafficLanes> speed_lo{20.0, 16.0, 12.0};
  std::array<double, kNumTrafficLanes> speed_hi{22.0, 19.0, 15.0};
  /// Centre-to-centre spacing of consecutive cars of a lane, uniform in [gap_lo, gap_hi] m.
  double gap_lo = 80.0, gap_hi = 250.0;
  /// The first car of each lane is this far ahead of the ego at the start, plus U[0, gap_lo] m
  /// (so traffic reaches the ego within seconds: the discounted μ weighs the first 30 s most).
  double first_ahead = 15.0;
  bool operator==(const TrafficSettings&) const = default;
  /// Speeds below the ego's and ordered, gaps > 11 car lengths (at most one car in the window).
  Status Validate() const;
};

/// One car of the traffic.
struct Car {
  double x = 0.0;      ///< m along the road (the ego starts at 0)
  int lane = 2;        ///< 1..3
  bool hit = false;    ///< the ego has collided with it
  int id = 0;
};

/// What the MDP sees of a simulator state: the ego's lateral index and, per traffic lane, the cell
/// floor(d) of the car in the window (kNoCar: none).
struct DiscreteState {
  int lateral = 8;
  std::array<int, kNumTrafficLanes> cell{kNoCar, kNoCar, kNoCar};
  bool operator==(const DiscreteState&) const = default;
};

/// See the file comment.
class Simulator {
 public:
  Simulator(const TrafficSettings& traffic, uint64_t seed);

  /// One 0.1 s step steering toward lane `target` (clamped to 0..4): lateral, then traffic, then
  /// collisions counted.
  void Step(int target);

  int lateral() const { return lateral_; }
  int lane() const { return LaneOfLateral(lateral_); }
  int target() const { return target_; }
  double ego_x() const { return ego_x_; }
  /// The ego's lateral position in m from the left edge of the off-road-left lane.
  double ego_y() const { return (static_cast<double>(lateral_) / kQuarters + 0.5) * kLaneWidth; }
  /// Drawn heading (rad, positive toward the right lanes), a filtered lateral speed.
  double heading() const { return heading_; }
  int steps() const { return steps_; }
  /// Distinct cars the ego has collided with so far.
  int collisions() const { return collisions_; }
  /// True while the ego overlaps a car of its lane (the collision feature).
  bool colliding() const;
  const std::vector<Car>& cars() const { return cars_; }
  /// m/s of traffic lane 1..3.
  double lane_speed(int lane) const { return lane_speed_[static_cast<size_t>(lane - 1)]; }
  uint64_t seed() const { return seed_; }
  const TrafficSettings& traffic() const { return traffic_; }

  /// Signed distance (car lengths) of `car` from the ego.
  double Distance(const Car& car) const { return (car.x - ego_x_) / kCarLength; }
  /// The discretised state (exact: the features of Discretise() are the features of this state).
  DiscreteState Discretise() const;
  /// FNV-1a over every variable of the state.
  uint64_t Digest() const;

 private:
  void Spawn();
  void CountCollisions();
  TrafficSettings traffic_;
  uint64_t seed_ = 0;
  std::vector<engine::Rng> rng_;  // one stream per traffic lane
  std::array<double, kNumTrafficLanes> lane_speed_{};
  std::array<double, kNumTrafficLanes> next_spawn_{};
  std::vector<Car> cars_;
  int next_id_ = 0;
  int lateral_ = 8;  // the middle lane's centre
  int target_ = 2;
  double ego_x_ = 0.0;
  double heading_ = 0.0;
  int steps_ = 0;
  int collisions_ = 0;
};

}  // namespace apprentice::tasks::highway
