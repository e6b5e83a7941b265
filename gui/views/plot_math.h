#pragma once
// The mathematics behind the learning plots, kept free of ImGui so it can be unit-tested: a 2-D
// PCA with a sign convention that keeps the picture from flipping between frames, the 2-D convex
// hull (Andrew's monotone chain), nice linear and log-10 axis ticks, padded data ranges and an
// equal-aspect fit. Thread contract: pure functions on values.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/result.h"

namespace apprentice::gui::plot {

/// A closed interval [lo, hi] of data values.
struct Range {
  double lo = 0.0;
  double hi = 1.0;
  double Span() const { return hi - lo; }
};

/// The smallest range holding every finite value (NaN/inf ignored); {0, 1} when there is none.
Range DataRange(const std::vector<double>& values);

/// `r` widened by `fraction` of its span on each side. A degenerate range (span 0) is widened to
/// ±max(|lo|·0.1, 0.5·`min_half_span`) around its value first, so a single point still has an axis.
Range Padded(Range r, double fraction, double min_half_span = 1.0);

/// Equal aspect ratio: widens whichever of `x`, `y` needs it (about its centre) so that one data
/// unit spans the same number of pixels on both axes of a `width_px` × `height_px` plot area.
void EqualAspect(Range& x, Range& y, double width_px, double height_px);

/// 1, 2 or 5 times a power of ten, close to span / target_ticks.
double NiceStep(double span, int target_ticks);

/// The multiples of NiceStep(r.Span(), target_ticks) inside `r` (ends included within 1e-9 steps).
/// At least two where the range has any span (the target doubles until two fit).
std::vector<double> NiceTicks(Range r, int target_ticks);
/// The multiples of `step` inside `r`.
std::vector<double> NiceTicksOfStep(Range r, double step);

/// A tick label: as many decimals as `step` needs (none for step ≥ 1), never "-0".
std::string FormatTick(double value, double step);

/// Ticks of a log-10 axis over [lo, hi] (lo > 0): the powers of ten inside; where fewer than
/// three decades are shown, also 2·10^k and 5·10^k; where more than `max_ticks` powers would
/// be shown, every n-th power; at least two where hi > lo (under a decade: 1, 2, 3, 5·10^k, or
/// lo and hi themselves). Values in ascending order.
std::vector<double> LogTicks(double lo, double hi, int max_ticks = 8);

/// A log-axis label: "1e-3", "0.01", "0.5", "2", "100", "1e+04" (short and exact for 1/2/5·10^k).
std::string FormatLogTick(double value);

/// The smallest strictly positive finite value, or 0 when there is none (log axes clamp to it).
double SmallestPositive(const std::vector<double>& values);

/// A 2-D principal-component projection of points in R^k.
struct Pca2 {
  Eigen::VectorXd mean;     ///< centre of the fitted points (k)
  Eigen::MatrixXd axes;     ///< k × 2, orthonormal columns PC1, PC2 (a zero column when k < 2)
  Eigen::Vector2d variance = Eigen::Vector2d::Zero();  ///< eigenvalues of PC1, PC2
  double total_variance = 0.0;                         ///< trace of the covariance
  /// Fraction of the total variance on PC1, PC2 (0 when the total is 0).
  Eigen::Vector2d Explained() const;
  /// The coordinates (PC1, PC2) of `p`.
  Eigen::Vector2d Project(const Eigen::VectorXd& p) const;
};

/// Fits the PCA of `points` (all of the same size k ≥ 1; at least one point): centre, population
/// covariance, top-2 eigenvectors (Eigen's SelfAdjointEigenSolver). Sign convention, so the
/// picture does not flip while points are added or reordered: each axis is oriented so that
/// `anchor` (e.g. μ_E; may be empty) has a positive coordinate on it; where the anchor's
/// coordinate is ~0 (below 1e-9 of the data's spread) or there is no anchor, so that the axis'
/// largest-magnitude component is positive (the lowest index among near-equal ones).
Pca2 FitPca2(const std::vector<Eigen::VectorXd>& points, const Eigen::VectorXd& anchor = {});

/// Indices of the convex hull's vertices of `points`, counter-clockwise (in a y-up frame), starting
/// from the lowest-x (then lowest-y) point; collinear and duplicate points are dropped. Fewer than
/// three distinct points give those points (0, 1 or 2 indices); all collinear gives the two ends.
std::vector<int> ConvexHull(const std::vector<Eigen::Vector2d>& points);

/// The point of conv{points} nearest to `target`, in full dimension (Wolfe's min-norm point of
/// {target − p_j}, engine/learners/min_norm_point.h): the foot of the margin segment for learners
/// whose records carry no μ̄. Fails on an empty set or points of another size.
Result<Eigen::VectorXd> NearestHullPoint(const std::vector<Eigen::VectorXd>& points, const Eigen::VectorXd& target);

}  // namespace apprentice::gui::plot
