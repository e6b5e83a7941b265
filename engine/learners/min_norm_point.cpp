#include "engine/learners/min_norm_point.h"

#include <Eigen/Dense>
#include <algorithm>
#include <limits>
#include <vector>

namespace apprentice::learners {
namespace {

// Affine minimiser of the points in the corral: α = argmin ‖Q α‖ s.t. Σα = 1 (Wolfe's step 2).
// Written as q₀ + D β with D = [q_i − q₀] and solved by a complete orthogonal decomposition, which
// gives the least-norm β when the corral is (numerically) affinely dependent instead of the
// arbitrary answer a singular normal-equation solve gives; α = (1 − Σβ, β).
Eigen::VectorXd AffineMinimizer(const Eigen::MatrixXd& q) {
  const Eigen::Index m = q.cols();
  Eigen::VectorXd alpha(m);
  if (m == 1) {
    alpha[0] = 1.0;
    return alpha;
  }
  const Eigen::MatrixXd d = q.rightCols(m - 1).colwise() - q.col(0);
  const Eigen::VectorXd beta = d.completeOrthogonalDecomposition().solve(-q.col(0));
  alpha[0] = 1.0 - beta.sum();
  alpha.tail(m - 1) = beta;
  return alpha;
}

}  // namespace

Result<MinNormPointResult> MinNormPoint(const Eigen::MatrixXd& points,
                                        const MinNormPointOptions& options) {
  const Eigen::Index n = points.cols();
  if (n == 0) return Error{"min-norm point: the point set is empty"};
  if (!points.allFinite()) return Error{"min-norm point: a coordinate is not finite"};
  const Eigen::VectorXd sq = points.colwise().squaredNorm().transpose();
  const double scale = std::max(sq.maxCoeff(), 1e-300);

  // start at the point of least norm
  Eigen::Index first = 0;
  sq.minCoeff(&first);
  std::vector<Eigen::Index> corral{first};
  Eigen::VectorXd lambda = Eigen::VectorXd::Ones(1);  // weights of the corral's points
  Eigen::VectorXd x = points.col(first);
  MinNormPointResult out;

  auto gather = [&]() {
    Eigen::MatrixXd q(points.rows(), static_cast<Eigen::Index>(corral.size()));
    for (size_t i = 0; i < corral.size(); ++i) q.col(static_cast<Eigen::Index>(i)) = points.col(corral[i]);
    return q;
  };

  // ‖x‖² at the start of the previous major cycle: Wolfe's method lowers it strictly in every
  // major cycle in exact arithmetic. In floating point a new point can come out of the minor
  // cycles with weight ≤ 0 (a corral that is affinely dependent to round-off) and be dropped
  // again, leaving x where it was, and the next major cycle picks the same point: the loop that
  // used to run into the guard (Fig. 4's world 1). A major cycle that does not lower ‖x‖² by more
  // than the optimality tolerance ends the search; x is then optimal to that tolerance up to the
  // round-off of the corral, and `gap` reports how far (tests compare it with a slow reference).
  double previous_norm = std::numeric_limits<double>::infinity();
  while (true) {
    if (++out.iterations > options.max_iterations)
      return Error{"min-norm point: no convergence within the iteration guard"};
    // step 1: the point most opposed to x; stop when x is (numerically) optimal
    Eigen::Index j = 0;
    (points.transpose() * x).minCoeff(&j);
    const double norm = x.squaredNorm();
    out.gap = (norm - x.dot(points.col(j))) / scale;
    if (out.gap <= options.tolerance) break;
    if (std::find(corral.begin(), corral.end(), j) != corral.end()) break;  // degenerate: optimal
    if (previous_norm - norm <= options.tolerance * scale) break;           // no progress: round-off
    previous_norm = norm;
    corral.push_back(j);
    lambda.conservativeResize(lambda.size() + 1);
    lambda[lambda.size() - 1] = 0.0;

    // steps 2–3: minor cycles until the affine minimiser lies in the corral's relative interior
    while (true) {
      if (++out.iterations > options.max_iterations)
        return Error{"min-norm point: no convergence within the iteration guard"};
      const Eigen::MatrixXd q = gather();
      const Eigen::VectorXd alpha = AffineMinimizer(q);
      if ((alpha.array() > options.zero_weight).all()) {
        lambda = alpha;
        x = q * lambda;
        break;
      }
      // move from λ toward α until the first weight hits zero
      double theta = 1.0;
      for (Eigen::Index i = 0; i < alpha.size(); ++i)
        if (alpha[i] <= options.zero_weight && lambda[i] - alpha[i] > 0.0)
          theta = std::min(theta, lambda[i] / (lambda[i] - alpha[i]));
      lambda = theta * alpha + (1.0 - theta) * lambda;
      // drop the points whose weight vanished (at least the one that set θ)
      std::vector<Eigen::Index> kept;
      std::vector<double> kept_w;
      for (Eigen::Index i = 0; i < lambda.size(); ++i)
        if (lambda[i] > options.zero_weight) {
          kept.push_back(corral[static_cast<size_t>(i)]);
          kept_w.push_back(lambda[i]);
        }
      if (kept.empty()) {  // cannot happen in exact arithmetic; keep the largest weight
        Eigen::Index best = 0;
        lambda.maxCoeff(&best);
        kept = {corral[static_cast<size_t>(best)]};
        kept_w = {1.0};
      }
      corral = kept;
      lambda = Eigen::Map<Eigen::VectorXd>(kept_w.data(), static_cast<Eigen::Index>(kept_w.size()));
      lambda /= lambda.sum();
      x = gather() * lambda;
    }
  }

  out.weights = Eigen::VectorXd::Zero(n);
  for (size_t i = 0; i < corral.size(); ++i) out.weights[corral[i]] = lambda[static_cast<Eigen::Index>(i)];
  out.point = points * out.weights;
  return out;
}

}  // namespace apprentice::learners
