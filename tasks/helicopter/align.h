#pragma once
// Trajectory learning from several imperfect flights (docs/helicopter.md, "The intended
// trajectory"). Time alignment is dynamic time warping (Sakoe & Chiba 1978; in place of the EM /
// Kalman-smoother alignment of Coates, Abbeel & Ng 2008): the warping path that minimises the sum
// of d(a_i, b_j) = (Δx)² + (Δz)² + (2 m/rad · Δθ)² with steps (1,0), (0,1), (1,1) from (0,0) to
// (n−1, m−1). The intended trajectory is the DTW barycentre (Petitjean et al. 2011): start from
// the flight of median length, align every flight to it, average at each of its time steps the
// samples aligned there (states and controls), and repeat 3 times; its variance is the population
// variance across the flights of their aligned samples.

#include <functional>
#include <utility>
#include <vector>

#include "engine/result.h"
#include "tasks/helicopter/flights.h"

namespace apprentice::tasks::helicopter {

/// The alignment's distance between two states (see the file comment).
double AlignmentDistance(const State& a, const State& b);

struct Warp {
  double cost = 0.0;                      ///< Σ d along the path
  std::vector<std::pair<int, int>> path;  ///< (i, j) from (0, 0) to (n−1, m−1)
};
/// DTW of two sequences under `dist` (n·m time and memory).
Warp DynamicTimeWarp(int n, int m, const std::function<double(int, int)>& dist);
Warp AlignStates(const std::vector<State>& a, const std::vector<State>& b);

/// RMS over a DTW path of the position error (m) and of the pitch error (rad).
struct AlignedError {
  double position = 0.0, pitch = 0.0;
};
AlignedError AlignedRms(const std::vector<State>& a, const std::vector<State>& b);

struct IntendedTrajectory {
  std::vector<State> states;         ///< the aligned mean, on the reference flight's clock
  std::vector<Controls> controls;
  std::vector<State> state_variance;
  std::vector<Controls> control_variance;
  /// per flight, the flight's sample aligned to each time step (the first one where several are)
  std::vector<std::vector<int>> aligned_index;
  int reference_flight = 0;          ///< the flight of median length the clock is taken from
  int Size() const { return static_cast<int>(states.size()); }
};
/// Fails with fewer than two flights. `aligned(done, total)`, when given, is called after each
/// flight's alignment (total = iterations × flights); when it returns false the learning stops
/// with the error "cancelled".
Result<IntendedTrajectory> LearnIntendedTrajectory(const std::vector<Flight>& flights, int iterations = 3,
                                                   const std::function<bool(int done, int total)>& aligned = {});

}  // namespace apprentice::tasks::helicopter
