#pragma once
// What the parking-lot task's session files (session*.cpp) share: helpers, constants and the types
// its runs keep. Internal to tasks/parking_lot/.

#include "tasks/parking_lot/session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include "engine/input.h"
#include "tasks/parking_lot/hybrid_astar.h"
#include "tasks/parking_lot/lot_draw.h"

namespace apprentice::tasks::parking {

namespace detail {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;
inline constexpr double kSnapMetres = 0.5;
inline constexpr double kSnapAngle = 15.0 * kDeg;
inline constexpr double kSampleRate = 10.0;  // Hz, as the shipped demonstrations

inline engine::Vec2 V(const pk::Vec2& p) { return {static_cast<float>(p.x()), static_cast<float>(p.y())}; }
inline pk::Vec2 P(engine::Vec2 v) { return {v.x, v.y}; }

inline std::string Fixed(double v, int digits = 1) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

inline std::vector<pk::Vec2> Footprint(const pk::CarShape& car, const pk::Pose& pose) {
  const auto c = car.FootprintAt(pose).Corners();
  return {c.begin(), c.end()};
}

inline pk::Vec2 Centroid(const std::vector<pk::Vec2>& pts) {
  pk::Vec2 c = pk::Vec2::Zero();
  for (const pk::Vec2& p : pts) c += p;
  return pts.empty() ? c : pk::Vec2(c / static_cast<double>(pts.size()));
}

inline pk::Vec2 Rotate(const pk::Vec2& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// the reverse share of a behaviour's paths: reverse length / length, over every goal
inline double ReverseShare(const Eigen::VectorXd& mu) {
  return mu.size() > pk::kReverseLength && mu[pk::kLength] > 0 ? mu[pk::kReverseLength] / mu[pk::kLength] : 0.0;
}

inline engine::Json FeaturesJson(const Eigen::VectorXd& phi) {
  engine::Json j = engine::Json::object();
  const auto& names = pk::FeatureNames();
  for (int k = 0; k < phi.size() && k < static_cast<int>(names.size()); ++k) j[names[k]] = phi[k];
  return j;
}

inline bool SameVector(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && (a.size() == 0 || (a.array() == b.array()).all());
}


}  // namespace detail

}  // namespace apprentice::tasks::parking
