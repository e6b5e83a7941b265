#pragma once
// The highway's features and its discretised MDP (docs/highway.md, "Features" and "The RL step").
//
// Features (k = 15; Abbeel & Ng 2004 §5.2): 0–4 the ego's lane (off-road left, left, middle,
// right, off-road right); 5–14 the distance bin of the closest car in the ego's lane, bins −7 … +2
// car lengths (index 5 + bin + 7; bin 0, index 12, is the collision). sim.h gives the bin edges.
// A lane with no car in a bin (every off-road lane) has all ten distance features 0.
//
// The MDP: a state is the ego's lateral index p (0..16) and, per traffic lane, the cell floor(d)
// of its car in the window −8 ≤ d < 3 (the ten bins' span) or "none" (12 values): 17·12³ = 29,376 states, 5 actions.
// The features are a function of the state, so φ of a simulator state is exactly φ of its
// discretised state. The dynamics are the approximation: p moves as in the simulator
// (deterministic); each lane's car moves back one cell per step with probability
// p_l = (25 − v̄_l)·Δt/L (v̄_l the lane's mean speed), a lane without a car gets one in cell 2 with
// probability q_l = Δt·(25 − v̄_l)/(ḡ − 11L) (ḡ the mean spacing: the mean time with no car in the
// window), lanes independent. Start: the middle lane, no car in the window (as every episode).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/mdp.h"
#include "engine/result.h"
#include "tasks/highway/sim.h"

namespace apprentice::tasks::highway {

inline constexpr int kNumFeatures = 15;
inline constexpr int kFirstDistanceFeature = 5;
inline constexpr int kCollisionFeature = kFirstDistanceFeature + 7;  ///< bin 0
inline constexpr int kLaneCodes = kWindowAhead - kWindowBehind + 1;  ///< none + 13 cells
inline constexpr int kNumStates = kLateralPositions * kLaneCodes * kLaneCodes * kLaneCodes;
inline constexpr double kGamma = 0.99;

/// "off-road left" … "off-road right", "car −7" … "car −1", "collision", "car +1", "car +2".
const std::vector<std::string>& FeatureNames();
/// The distance bin (−7..2) of a car at cell floor(d) = `cell`, or kNoCar outside the bins.
int BinOfCell(int cell);
/// The bin of a distance d in car lengths (the definition; BinOfCell(CellOfDistance(d)) equals it).
int BinOfDistance(double d);
/// The feature index of the distance bin `bin` (−7..2).
constexpr int DistanceFeature(int bin) { return kFirstDistanceFeature + bin + 7; }

/// The MDP's index of a discrete state and back.
int StateIndex(const DiscreteState& s);
DiscreteState StateOf(int index);
/// φ of a discrete state (dense, k = 15).
Eigen::VectorXd Features(const DiscreteState& s);
/// The two non-zero feature indices of a state (lane, distance or −1).
std::pair<int, int> ActiveFeatures(const DiscreteState& s);

/// Per-lane probabilities of the MDP's traffic chain (see the file comment).
struct TrafficChain {
  std::array<double, kNumTrafficLanes> move{};    ///< p_l: a car moves back one cell
  std::array<double, kNumTrafficLanes> arrive{};  ///< q_l: a car enters cell 2
};
TrafficChain ChainOf(const TrafficSettings& traffic);

/// The MDP above (γ = 0.99, start at the middle lane with no car in the window); fails when the
/// traffic settings are not valid.
Result<engine::TabularMdp> BuildHighwayMdp(const TrafficSettings& traffic);

}  // namespace apprentice::tasks::highway
