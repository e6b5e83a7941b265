#pragma once
// The five driving styles of Abbeel & Ng 2004 (§5.2) as scripted drivers over the simulator's
// state (they see the traffic as it is, not the MDP's cells), and the demonstrations they drive.
//
//   nice             avoid collisions; prefer right > middle > left > off-road (right, then left)
//   nasty            hit as many cars as possible: steer for the car it can reach soonest
//   right-lane-nice  drive in the right lane; off-road right to avoid a car, back when it passed
//   right-lane-nasty drive off-road right; into the right lane to hit a car, back when it passed
//   middle-lane      the middle lane, ignoring the other cars
//
// docs/highway.md gives their thresholds. Thread contract: pure functions.

#include <string>
#include <vector>

#include "engine/result.h"
#include "tasks/highway/sim.h"

namespace apprentice::tasks::highway {

/// "nice", "nasty", "right-lane-nice", "right-lane-nasty", "middle-lane" (Table 1's order).
const std::vector<std::string>& StyleNames();
/// "Nice", "Nasty", "Right lane nice", … (Table 1's headings).
std::string StyleLabel(const std::string& style);
bool IsStyle(const std::string& style);

/// The action (target lane 0..4) the style takes in the simulator's state; fails on an unknown style.
Result<int> StyleAction(const std::string& style, const Simulator& sim);

}  // namespace apprentice::tasks::highway
