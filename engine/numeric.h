#pragma once
// Small numerically careful helpers shared by the solvers and learners.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/policy.h"

namespace apprentice::engine {

/// log Σ exp(x_i), max-shifted; −∞ when every x_i is −∞ (never NaN from an empty sum).
inline double LogSumExp(const double* x, int n) {
  double m = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) m = std::max(m, x[i]);
  if (!std::isfinite(m)) return m;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += std::exp(x[i] - m);
  return m + std::log(sum);
}

/// Row-wise softmax of Q; rows that are all −∞ become uniform.
inline PolicyTable SoftmaxRows(const PolicyTable& q) {
  PolicyTable p(q.rows(), q.cols());
  for (Eigen::Index s = 0; s < q.rows(); ++s) {
    const double lse = LogSumExp(q.row(s).data(), static_cast<int>(q.cols()));
    if (!std::isfinite(lse)) {
      p.row(s).setConstant(1.0 / static_cast<double>(q.cols()));
      continue;
    }
    double sum = 0.0;
    for (Eigen::Index a = 0; a < q.cols(); ++a) sum += p(s, a) = std::exp(q(s, a) - lse);
    p.row(s) /= sum;  // exact normalisation against rounding
  }
  return p;
}

/// The lowest index whose value is within `tolerance` of the maximum.
template <typename Row>
ActionId TieBrokenArgmax(const Row& row, double tolerance) {
  const double best = row.maxCoeff();
  for (Eigen::Index a = 0; a < row.size(); ++a)
    if (row[a] >= best - tolerance) return static_cast<ActionId>(a);
  return 0;
}

}  // namespace apprentice::engine
