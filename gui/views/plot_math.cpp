#include "gui/views/plot_math.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "engine/learners/min_norm_point.h"

namespace apprentice::gui::plot {

Range DataRange(const std::vector<double>& values) {
  Range r{INFINITY, -INFINITY};
  for (double v : values)
    if (std::isfinite(v)) r.lo = std::min(r.lo, v), r.hi = std::max(r.hi, v);
  if (r.lo > r.hi) return Range{0.0, 1.0};
  return r;
}

Range Padded(Range r, double fraction, double min_half_span) {
  if (!(r.Span() > 0.0)) {
    const double half = std::max(std::abs(r.lo) * 0.1, 0.5 * min_half_span);
    r = Range{r.lo - half, r.lo + half};
  }
  const double pad = r.Span() * fraction;
  return Range{r.lo - pad, r.hi + pad};
}

void EqualAspect(Range& x, Range& y, double width_px, double height_px) {
  if (!(width_px > 0.0) || !(height_px > 0.0) || !(x.Span() > 0.0) || !(y.Span() > 0.0)) return;
  // units per pixel; the larger one wins, the other axis is widened to match
  const double ux = x.Span() / width_px, uy = y.Span() / height_px;
  if (ux > uy) {
    const double c = 0.5 * (y.lo + y.hi), half = 0.5 * ux * height_px;
    y = Range{c - half, c + half};
  } else {
    const double c = 0.5 * (x.lo + x.hi), half = 0.5 * uy * width_px;
    x = Range{c - half, c + half};
  }
}

double NiceStep(double span, int target_ticks) {
  if (!(span > 0.0) || !std::isfinite(span)) return 1.0;
  const double raw = span / std::max(1, target_ticks);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / magnitude;
  return (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * magnitude;
}

std::vector<double> NiceTicks(Range r, int target_ticks) {
  std::vector<double> ticks;
  // an axis needs two ticks to be read: a short plot's target of 2 can land one multiple of a
  // coarse step inside (0.5 on [0.1, 0.9]), so the target doubles until two fit
  for (int target = std::max(1, target_ticks), tries = 0; tries < 4; target *= 2, ++tries) {
    ticks = NiceTicksOfStep(r, NiceStep(r.Span(), target));
    if (ticks.size() >= 2 || !(r.Span() > 0.0)) break;
  }
  return ticks;
}

std::vector<double> NiceTicksOfStep(Range r, double step) {
  std::vector<double> ticks;
  const double first = std::ceil(r.lo / step - 1e-9);
  for (double k = first;; k += 1.0) {
    const double v = k * step;
    if (v > r.hi + step * 1e-9 || ticks.size() > 1000) break;
    ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  }
  return ticks;
}

std::string FormatTick(double value, double step) {
  const int decimals = step >= 1.0 ? 0 : std::min(12, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  // "-0", "-0.00": a rounded zero carries no sign
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

std::vector<double> LogTicks(double lo, double hi, int max_ticks) {
  std::vector<double> ticks;
  if (!(lo > 0.0) || !(hi >= lo) || !std::isfinite(hi)) return ticks;
  const int k0 = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
  const int k1 = static_cast<int>(std::floor(std::log10(hi) + 1e-9));
  const int decades = k1 - k0 + 1;
  const auto inside = [&](double v) { return v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9); };
  if (decades < 3) {
    for (int k = k0 - 1; k <= k1; ++k)
      for (double m : {1.0, 2.0, 5.0}) {
        const double v = m * std::pow(10.0, k);
        if (inside(v)) ticks.push_back(v);
      }
    // under a decade two of 1, 2, 5 may not fit ([0.27, 0.9]): 1, 2, 3, 5 (every digit would
    // pile up at the top of a short log axis), else the ends
    if (ticks.size() < 2) {
      ticks.clear();
      for (int k = k0 - 1; k <= k1; ++k)
        for (double m : {1.0, 2.0, 3.0, 5.0})
          if (inside(m * std::pow(10.0, k))) ticks.push_back(m * std::pow(10.0, k));
    }
    if (ticks.size() < 2 && hi > lo) {
      // the ends, rounded inwards to two significant digits so their labels stay short
      const auto two_digits = [](double v, bool up) {
        const double unit = std::pow(10.0, std::floor(std::log10(v)) - 1);
        return (up ? std::ceil(v / unit - 1e-9) : std::floor(v / unit + 1e-9)) * unit;
      };
      const double a = two_digits(lo, true), b = two_digits(hi, false);
      ticks = a < b ? std::vector<double>{a, b} : std::vector<double>{lo, hi};
    }
    return ticks;
  }
  const int every = std::max(1, (decades + std::max(1, max_ticks) - 1) / std::max(1, max_ticks));
  for (int k = k0; k <= k1; ++k)
    if ((k - k0) % every == 0) ticks.push_back(std::pow(10.0, k));
  return ticks;
}

std::string FormatLogTick(double value) {
  char buf[32];
  if (value >= 1e-2 && value < 1e4) {
    std::snprintf(buf, sizeof buf, "%g", value);
  } else {
    // m·10^e with m in [1, 10): "1e-3", "2e-5", "5e6"
    const int e = static_cast<int>(std::floor(std::log10(value) + 1e-9));
    const double m = value / std::pow(10.0, e);
    std::snprintf(buf, sizeof buf, "%.2ge%d", m, e);
  }
  return buf;
}

double SmallestPositive(const std::vector<double>& values) {
  double best = 0.0;
  for (double v : values)
    if (std::isfinite(v) && v > 0.0 && (best == 0.0 || v < best)) best = v;
  return best;
}

Eigen::Vector2d Pca2::Explained() const {
  if (!(total_variance > 0.0)) return Eigen::Vector2d::Zero();
  return variance / total_variance;
}

Eigen::Vector2d Pca2::Project(const Eigen::VectorXd& p) const {
  return axes.transpose() * (p - mean);
}

namespace {

// the largest-magnitude component positive; near-equal magnitudes: the lowest index decides
void OrientByLargestComponent(Eigen::Ref<Eigen::VectorXd> v) {
  const double biggest = v.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (std::abs(v[i]) >= biggest * (1.0 - 1e-9)) {
      if (v[i] < 0.0) v = -v;
      return;
    }
}

}  // namespace

Pca2 FitPca2(const std::vector<Eigen::VectorXd>& points, const Eigen::VectorXd& anchor) {
  Pca2 pca;
  const Eigen::Index k = points.empty() ? 0 : points.front().size();
  pca.mean = Eigen::VectorXd::Zero(k);
  pca.axes = Eigen::MatrixXd::Zero(k, 2);
  if (points.empty() || k == 0) return pca;
  for (const auto& p : points) pca.mean += p;
  pca.mean /= static_cast<double>(points.size());
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(k, k);
  for (const auto& p : points) {
    const Eigen::VectorXd d = p - pca.mean;
    cov.noalias() += d * d.transpose();
  }
  cov /= static_cast<double>(points.size());
  pca.total_variance = cov.trace();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(cov);
  // eigenvalues ascending: the last two are PC1, PC2
  const int shown = static_cast<int>(std::min<Eigen::Index>(2, k));
  for (int j = 0; j < shown; ++j) {
    pca.axes.col(j) = solver.eigenvectors().col(k - 1 - j);
    pca.variance[j] = std::max(0.0, solver.eigenvalues()[k - 1 - j]);
  }
  // no variance at all: the first two coordinate axes, so a single point still shows
  if (!(pca.total_variance > 0.0)) {
    pca.axes.setZero();
    for (int j = 0; j < shown; ++j) pca.axes(j, j) = 1.0;
    pca.variance.setZero();
  }
  const double spread = std::sqrt(std::max(pca.total_variance, 0.0));
  for (int j = 0; j < shown; ++j) {
    auto axis = pca.axes.col(j);
    const double a = anchor.size() == k ? axis.dot(anchor - pca.mean) : 0.0;
    if (anchor.size() == k && std::abs(a) > 1e-9 * std::max(spread, 1e-300)) {
      if (a < 0.0) axis = -axis;
    } else {
      OrientByLargestComponent(axis);
    }
  }
  return pca;
}

std::vector<int> ConvexHull(const std::vector<Eigen::Vector2d>& points) {
  const int n = static_cast<int>(points.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  const auto less = [&](int a, int b) {
    return points[a].x() < points[b].x() || (points[a].x() == points[b].x() && points[a].y() < points[b].y());
  };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return less(a, b) || (!less(b, a) && a < b); });
  // duplicates: keep the first index of each distinct point
  order.erase(std::unique(order.begin(), order.end(), [&](int a, int b) { return points[a] == points[b]; }),
              order.end());
  const int m = static_cast<int>(order.size());
  if (m < 3) return order;
  const auto cross = [&](int o, int a, int b) {
    const Eigen::Vector2d u = points[a] - points[o], v = points[b] - points[o];
    return u.x() * v.y() - u.y() * v.x();
  };
  std::vector<int> hull(2 * m);
  int h = 0;
  // lower chain, then upper chain; a non-positive turn drops the middle point (collinear too)
  for (int i = 0; i < m; ++i) {
    while (h >= 2 && cross(hull[h - 2], hull[h - 1], order[i]) <= 0) --h;
    hull[h++] = order[i];
  }
  for (int i = m - 2, lower = h + 1; i >= 0; --i) {
    while (h >= lower && cross(hull[h - 2], hull[h - 1], order[i]) <= 0) --h;
    hull[h++] = order[i];
  }
  hull.resize(h - 1);  // the last point repeats the first
  if (hull.size() == 2 && hull[0] == hull[1]) hull.resize(1);
  return hull;
}

Result<Eigen::VectorXd> NearestHullPoint(const std::vector<Eigen::VectorXd>& points, const Eigen::VectorXd& target) {
  if (points.empty()) return Error{"the hull of no points"};
  Eigen::MatrixXd diffs(target.size(), static_cast<Eigen::Index>(points.size()));
  for (size_t j = 0; j < points.size(); ++j) {
    if (points[j].size() != target.size()) return Error{"hull points of another size than the target"};
    diffs.col(static_cast<Eigen::Index>(j)) = target - points[j];
  }
  auto mnp = learners::MinNormPoint(diffs);
  if (!mnp.ok()) return mnp.error();
  return Eigen::VectorXd(target - mnp->point);
}

}  // namespace apprentice::gui::plot
