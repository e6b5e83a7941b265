#pragma once
// The minimum-norm point of a convex hull, exactly (Wolfe 1976, "Finding the nearest point in a
// polytope", Math. Programming 11:128–149). Abbeel & Ng's max-margin step is this problem
// (ALGORITHMS.md §2: z* = the min-norm point of conv{μ_E − μ(j)}, t = ‖z*‖, w = z*/‖z*‖), and
// so is the final mixing QP λ* = argmin_{λ∈Δ} ‖μ_E − Σ λ_j μ(j)‖₂.

#include <Eigen/Core>

#include "engine/result.h"

namespace apprentice::learners {

struct MinNormPointOptions {
  /// Optimality: stop when ‖x‖² − min_j x·p_j ≤ tolerance · max_j ‖p_j‖² (Wolfe's Z1).
  double tolerance = 1e-14;
  /// Barycentric weights at or below this are treated as zero (Wolfe's Z2).
  double zero_weight = 1e-13;
  int max_iterations = 10'000;  ///< major + minor cycles; Wolfe's method is finite, this is a guard
};

/// x = Σ λ_j p_j, λ on the simplex, with ‖x‖₂ minimal. Thread contract: a value.
struct MinNormPointResult {
  Eigen::VectorXd point;    ///< x
  Eigen::VectorXd weights;  ///< λ (one per column of the input), λ ≥ 0, Σ λ = 1
  int iterations = 0;       ///< major + minor cycles used
  /// (‖x‖² − min_j x·p_j) / max_j ‖p_j‖² at the end: ≤ tolerance, or a little above it when the
  /// search stopped because round-off left no progress (see min_norm_point.cpp)
  double gap = 0.0;
};

/// The min-norm point of the convex hull of the columns of `points` (k × n, n ≥ 1). Fails on an
/// empty set, non-finite coordinates, or (never seen in practice) the iteration guard.
Result<MinNormPointResult> MinNormPoint(const Eigen::MatrixXd& points,
                                        const MinNormPointOptions& options = {});

}  // namespace apprentice::learners
