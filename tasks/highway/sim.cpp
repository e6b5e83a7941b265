#include "tasks/highway/sim.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace apprentice::tasks::highway {

const std::array<std::string, kNumLanes>& LaneNames() {
  static const std::array<std::string, kNumLanes> kNames = {"off-road left", "left", "middle", "right", "off-road right"};
  return kNames;
}

int CellOfDistance(double d) {
  if (!(d >= kWindowBehind) || !(d < kWindowAhead)) return kNoCar;
  return static_cast<int>(std::floor(d));
}

Status TrafficSettings::Validate() const {
  for (int l = 0; l < kNumTrafficLanes; ++l) {
    if (!(speed_lo[l] > 0.0) || !(speed_lo[l] <= speed_hi[l]) || !(speed_hi[l] < kEgoSpeed))
      return Error{"lane " + LaneNames()[static_cast<size_t>(l + 1)] + ": speeds must satisfy 0 < low <= high < " +
                   std::to_string(static_cast<int>(kEgoSpeed)) + " m/s (the ego is faster than the traffic)"};
  }
  const double window = (kWindowAhead - kWindowBehind) * kCarLength;
  if (!(gap_lo > window) || !(gap_lo <= gap_hi) || !(gap_hi <= 5000.0))
    return Error{"spacings must satisfy " + std::to_string(static_cast<int>(window)) +
                 " m < low <= high <= 5000 m (at most one car of a lane in the tracked window)"};
  if (!(first_ahead >= kWindowAhead * kCarLength) || !(first_ahead <= 5000.0))
    return Error{"the first car must start at least " + std::to_string(static_cast<int>(kWindowAhead * kCarLength)) +
                 " m ahead (outside the window) and at most 5000 m"};
  return Status::Ok();
}

Simulator::Simulator(const TrafficSettings& traffic, uint64_t seed) : traffic_(traffic), seed_(seed) {
  engine::Rng root(seed);
  for (int l = 0; l < kNumTrafficLanes; ++l) rng_.push_back(root.Split());
  for (int l = 0; l < kNumTrafficLanes; ++l) {
    engine::Rng& r = rng_[static_cast<size_t>(l)];
    lane_speed_[l] = traffic.speed_lo[l] + (traffic.speed_hi[l] - traffic.speed_lo[l]) * r.Uniform();
    next_spawn_[l] = traffic.first_ahead + traffic.gap_lo * r.Uniform();
  }
  Spawn();
  CountCollisions();
}

void Simulator::Spawn() {
  // cars exist from 100 m behind to 400 m ahead of the ego
  for (int l = 0; l < kNumTrafficLanes; ++l) {
    while (next_spawn_[l] < ego_x_ + 400.0) {
      cars_.push_back(Car{next_spawn_[l], l + 1, false, next_id_++});
      engine::Rng& r = rng_[static_cast<size_t>(l)];
      next_spawn_[l] += traffic_.gap_lo + (traffic_.gap_hi - traffic_.gap_lo) * r.Uniform();
    }
  }
  cars_.erase(std::remove_if(cars_.begin(), cars_.end(), [&](const Car& c) { return c.x < ego_x_ - 100.0; }),
              cars_.end());
}

void Simulator::CountCollisions() {
  const int l = lane();
  for (Car& c : cars_) {
    if (c.lane != l || c.hit) continue;
    const double d = Distance(c);
    if (d >= -1.0 && d < 1.0) c.hit = true, ++collisions_;
  }
}

bool Simulator::colliding() const {
  const int l = lane();
  for (const Car& c : cars_) {
    if (c.lane != l) continue;
    const double d = Distance(c);
    if (d >= -1.0 && d < 1.0) return true;
  }
  return false;
}

void Simulator::Step(int target) {
  target_ = std::clamp(target, 0, kNumLanes - 1);
  const int before = lateral_;
  lateral_ = NextLateral(lateral_, target_);
  // the drawn heading: lateral speed over forward speed, filtered (τ = 0.15 s)
  const double lateral_speed = (lateral_ - before) * kLaneWidth / kQuarters / kDt;
  const double a = kDt / (kDt + 0.15);
  heading_ += a * (std::atan2(lateral_speed, kEgoSpeed) - heading_);
  ego_x_ += kEgoSpeed * kDt;
  for (Car& c : cars_) c.x += lane_speed_[static_cast<size_t>(c.lane - 1)] * kDt;
  // the next car to spawn drives with its lane too, so spacings stay as drawn
  for (int l = 0; l < kNumTrafficLanes; ++l) next_spawn_[l] += lane_speed_[l] * kDt;
  ++steps_;
  Spawn();
  CountCollisions();
}

DiscreteState Simulator::Discretise() const {
  DiscreteState s;
  s.lateral = lateral_;
  for (const Car& c : cars_) {
    const int cell = CellOfDistance(Distance(c));
    if (cell != kNoCar) s.cell[static_cast<size_t>(c.lane - 1)] = cell;
  }
  return s;
}

namespace {
void Mix(uint64_t* h, const void* data, size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) *h = (*h ^ p[i]) * 0x100000001b3ull;
}
template <typename T>
void MixValue(uint64_t* h, const T& v) {
  Mix(h, &v, sizeof v);
}
}  // namespace

uint64_t Simulator::Digest() const {
  uint64_t h = 0xcbf29ce484222325ull;
  MixValue(&h, lateral_), MixValue(&h, target_), MixValue(&h, ego_x_), MixValue(&h, heading_);
  MixValue(&h, steps_), MixValue(&h, collisions_), MixValue(&h, next_id_);
  for (double v : lane_speed_) MixValue(&h, v);
  for (double v : next_spawn_) MixValue(&h, v);
  for (const Car& c : cars_) MixValue(&h, c.x), MixValue(&h, c.lane), MixValue(&h, c.hit), MixValue(&h, c.id);
  return h;
}

}  // namespace apprentice::tasks::highway
