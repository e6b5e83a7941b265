#include "tasks/parking_lot/features.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace apprentice::tasks::parking {

const std::vector<std::string>& FeatureNames() {
  static const std::vector<std::string> kNames{"length",     "reverse_length",     "cusps",
                                               "curvature",  "curvature_change",   "obstacle_proximity",
                                               "misalignment", "against_lane"};
  return kNames;
}

FeatureMap::FeatureMap(const Lot& lot, const DistanceField& field)
    : directions_(lot.PrincipalDirections()), lanes_(lot.lanes), car_(lot.car), field_(&field) {
  const auto [lo, hi] = lot.Bounds();
  scales_.length = std::max(1.0, (hi.x() - lo.x()) + (hi.y() - lo.y()));
  scales_.radius = lot.car.min_turn_radius;
}

double FeatureMap::Clearance(const Pose& pose) const {
  const Vec2 f(std::cos(pose.theta), std::sin(pose.theta));
  const double a = 0.5 * std::max(0.0, car_.length - car_.width);
  const Vec2 c = pose.Position();
  const double d = std::min({field_->At(c), field_->At(c + a * f), field_->At(c - a * f)});
  return d - 0.5 * car_.width;
}

double FeatureMap::ProximityPotential(double clearance) const {
  const double u = std::max(0.0, 1.0 - clearance / scales_.clearance0);
  return u * u;
}

double FeatureMap::Misalignment(double theta) const {
  double best = 1.0;
  for (double d : directions_) {
    const double s = std::sin(theta - d);
    best = std::min(best, s * s);
  }
  return directions_.empty() ? 0.0 : best;
}

double FeatureMap::AgainstLane(const Vec2& p, double travel) const {
  double nearest = std::numeric_limits<double>::infinity();
  const Lane* lane = nullptr;
  for (const Lane& l : lanes_) {
    const double d = PointSegmentDistance(p, l.from, l.to);
    if (d <= 0.5 * l.width && d < nearest) {
      nearest = d;
      lane = &l;
    }
  }
  if (!lane || lane->two_way) return 0.0;
  const Vec2 dir = (lane->to - lane->from).normalized();
  const double c = std::cos(travel) * dir.x() + std::sin(travel) * dir.y();
  return std::max(0.0, -c);
}

Eigen::VectorXd FeatureMap::Raw(const Path& path) const {
  Eigen::VectorXd raw = Eigen::VectorXd::Zero(kNumFeatures);
  bool have_prev = false;
  bool prev_reverse = false;
  double prev_kappa = 0.0;
  for (size_t i = 1; i < path.size(); ++i) {
    const Pose& a = path[i - 1].pose;
    const Pose& b = path[i].pose;
    const bool rev = path[i].reverse;
    const double chord = std::hypot(b.x - a.x, b.y - a.y);
    const double dtheta = WrapAngle(b.theta - a.theta);
    if (chord < 1e-9) continue;  // a standing car: no length, no turning
    const double half = 0.5 * dtheta;
    const double s = std::abs(half) > 1e-9 ? chord * half / std::sin(half) : chord;
    const double kappa = dtheta / s;
    // integrands at the step's midpoint
    const Pose mid{0.5 * (a.x + b.x), 0.5 * (a.y + b.y), a.theta + half};
    raw[kLength] += s;
    if (rev) raw[kReverseLength] += s;
    if (have_prev && rev != prev_reverse) raw[kCusps] += 1.0;
    raw[kCurvature] += kappa * kappa * s;
    if (have_prev) raw[kCurvatureChange] += std::abs(kappa - prev_kappa);
    raw[kProximity] += ProximityPotential(Clearance(mid)) * s;
    raw[kMisalignment] += Misalignment(mid.theta) * s;
    raw[kAgainstLane] += AgainstLane(mid.Position(), rev ? mid.theta + std::numbers::pi : mid.theta) * s;
    have_prev = true;
    prev_reverse = rev;
    prev_kappa = kappa;
  }
  return raw;
}

Eigen::VectorXd FeatureMap::Normalise(const Eigen::VectorXd& raw) const {
  Eigen::VectorXd phi = raw;
  const double L = scales_.length, rho = scales_.radius;
  phi[kLength] /= L;
  phi[kReverseLength] /= L;
  phi[kCusps] /= scales_.cusps;
  phi[kCurvature] *= rho * rho / L;
  phi[kCurvatureChange] *= rho / scales_.cusps;
  phi[kProximity] /= L;
  phi[kMisalignment] /= L;
  phi[kAgainstLane] /= L;
  return phi;
}

Eigen::VectorXd FeatureMap::Compute(const Path& path) const { return Normalise(Raw(path)); }

// ---- Maximum Margin Planning's loss ----

DemonstrationLoss::DemonstrationLoss(const FeatureMap& map, const DistanceField& field, const Path& demo,
                                     double distance)
    : origin_(field.origin()),
      resolution_(field.resolution()),
      columns_(field.columns()),
      rows_(field.rows()),
      length_scale_(map.scales().length),
      distance_(distance),
      near_(static_cast<size_t>(columns_) * rows_, 0) {
  // mark the nodes within `distance` of each demonstrated segment (a box around it, then exact)
  for (size_t k = 0; k < demo.size(); ++k) {
    const Vec2 a = demo[k].pose.Position();
    const Vec2 b = demo[k + 1 < demo.size() ? k + 1 : k].pose.Position();
    const Vec2 lo = a.cwiseMin(b).array() - distance, hi = a.cwiseMax(b).array() + distance;
    const int i0 = std::max(0, static_cast<int>(std::floor((lo.x() - origin_.x()) / resolution_)));
    const int j0 = std::max(0, static_cast<int>(std::floor((lo.y() - origin_.y()) / resolution_)));
    const int i1 = std::min(columns_ - 1, static_cast<int>(std::ceil((hi.x() - origin_.x()) / resolution_)));
    const int j1 = std::min(rows_ - 1, static_cast<int>(std::ceil((hi.y() - origin_.y()) / resolution_)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        char& cell = near_[static_cast<size_t>(j) * columns_ + i];
        if (!cell && PointSegmentDistance(origin_ + resolution_ * Vec2(i, j), a, b) <= distance) cell = 1;
      }
  }
}

bool DemonstrationLoss::Near(const Vec2& p) const {
  if (near_.empty()) return false;
  const int i = static_cast<int>(std::lround((p.x() - origin_.x()) / resolution_));
  const int j = static_cast<int>(std::lround((p.y() - origin_.y()) / resolution_));
  if (i < 0 || j < 0 || i >= columns_ || j >= rows_) return false;
  return near_[static_cast<size_t>(j) * columns_ + i] != 0;
}

double DemonstrationLoss::Compute(const Path& path) const {
  double off = 0.0;
  for (size_t i = 1; i < path.size(); ++i) {
    const Pose& a = path[i - 1].pose;
    const Pose& b = path[i].pose;
    const double chord = std::hypot(b.x - a.x, b.y - a.y);
    if (chord < 1e-9) continue;
    const double half = 0.5 * WrapAngle(b.theta - a.theta);
    const double s = std::abs(half) > 1e-9 ? chord * half / std::sin(half) : chord;
    if (!Near({0.5 * (a.x + b.x), 0.5 * (a.y + b.y)})) off += s;
  }
  return off / length_scale_;
}

}  // namespace apprentice::tasks::parking
