#include "tasks/highway/drivers.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apprentice::tasks::highway {

const std::vector<std::string>& StyleNames() {
  static const std::vector<std::string> kStyles = {"nice", "nasty", "right-lane-nice", "right-lane-nasty", "middle-lane"};
  return kStyles;
}

std::string StyleLabel(const std::string& style) {
  if (style == "nice") return "Nice";
  if (style == "nasty") return "Nasty";
  if (style == "right-lane-nice") return "Right lane nice";
  if (style == "right-lane-nasty") return "Right lane nasty";
  if (style == "middle-lane") return "Middle lane";
  return style;
}

bool IsStyle(const std::string& style) {
  return std::find(StyleNames().begin(), StyleNames().end(), style) != StyleNames().end();
}

namespace {

// closing speed of a lane in car lengths per step
double ClosingPerStep(const Simulator& sim, int lane) { return (kEgoSpeed - sim.lane_speed(lane)) * kDt / kCarLength; }

// steps from lateral index p until the car's centre is inside lane l's span [4l−2, 4l+1]
int StepsToEnter(int p, int lane) {
  const int lo = kQuarters * lane - 2, hi = kQuarters * lane + 1;
  return p < lo ? lo - p : p > hi ? p - hi : 0;
}

// steps from p until the centre has left lane l (0 when it is not in it)
int StepsToLeave(int p, int lane, int toward) {
  if (LaneOfLateral(p) != lane) return 0;
  const int lo = kQuarters * lane - 2, hi = kQuarters * lane + 1;
  return toward < lane ? p - lo + 1 : hi - p + 1;
}

// a car of lane l overlaps the ego at some step in [from, to] (steps from now)
bool CarInLaneDuring(const Simulator& sim, int lane, int from, int to) {
  if (lane < 1 || lane > kNumTrafficLanes) return false;
  const double c = ClosingPerStep(sim, lane);
  for (const Car& car : sim.cars()) {
    if (car.lane != lane) continue;
    const double d = sim.Distance(car);
    // d(t) = d − c·t overlaps while −1 ≤ d(t) < 1; safety margin of 0.3 car lengths each way
    const double d_from = d - c * from, d_to = d - c * to;
    if (d_to < 1.3 && d_from >= -1.3) return true;
  }
  return false;
}

// lane l can be reached and kept for `keep` steps without a collision on the way
bool SafeToReach(const Simulator& sim, int lane, int keep) {
  const int p = sim.lateral(), here = sim.lane();
  const int step = lane > here ? 1 : -1;
  // the lanes crossed: from the moment the centre enters until it leaves
  for (int l = here; l != lane; l += step) {
    const int enter = StepsToEnter(p, l);
    const int leave = enter + (l == here ? StepsToLeave(p, l, lane) : kQuarters);
    if (CarInLaneDuring(sim, l, enter, leave)) return false;
  }
  const int enter = StepsToEnter(p, lane);
  return !CarInLaneDuring(sim, lane, enter, enter + keep);
}

int Nice(const Simulator& sim) {
  static constexpr int kPreference[] = {3, 2, 1, 4, 0};
  for (int lane : kPreference)
    if (SafeToReach(sim, lane, 15)) return lane;
  return 4;  // off-road right: nothing there to hit
}

// the step at which the ego, steering for lane l now, first overlaps `car` (−1: never)
int StepOfHit(const Simulator& sim, const Car& car) {
  const int enter = StepsToEnter(sim.lateral(), car.lane);
  const double c = ClosingPerStep(sim, car.lane);
  const double d = sim.Distance(car);
  for (int t = enter; t < enter + 200; ++t) {
    const double dt = d - c * t;
    if (dt < -1.0) return -1;
    if (dt < 1.0) return t;
  }
  return -1;
}

int Nasty(const Simulator& sim) {
  // keep hitting the car it overlaps now
  if (sim.colliding()) return sim.lane();
  int best_lane = -1, best_t = std::numeric_limits<int>::max();
  for (const Car& car : sim.cars()) {
    if (car.hit) continue;
    const int t = StepOfHit(sim, car);
    if (t >= 0 && t < best_t) best_t = t, best_lane = car.lane;
  }
  return best_lane >= 0 ? best_lane : 2;  // wait in the middle: every lane one change away
}

int RightLaneNice(const Simulator& sim) { return SafeToReach(sim, 3, 15) ? 3 : 4; }

int RightLaneNasty(const Simulator& sim) {
  if (sim.colliding()) return 3;
  for (const Car& car : sim.cars()) {
    if (car.lane != 3 || car.hit) continue;
    // move in when the car would be reached just as the ego enters the lane
    const int t = StepOfHit(sim, car);
    if (t >= 0 && t <= StepsToEnter(sim.lateral(), 3)) return 3;
  }
  return 4;
}

}  // namespace

Result<int> StyleAction(const std::string& style, const Simulator& sim) {
  if (style == "nice") return Nice(sim);
  if (style == "nasty") return Nasty(sim);
  if (style == "right-lane-nice") return RightLaneNice(sim);
  if (style == "right-lane-nasty") return RightLaneNasty(sim);
  if (style == "middle-lane") return 2;
  return Error{"no driving style \"" + style + "\""};
}

}  // namespace apprentice::tasks::highway
