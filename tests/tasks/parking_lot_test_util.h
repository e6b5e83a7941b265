#pragma once
// Shared by the parking-lot planner tests: the preset lots and a weight vector in table order.

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

#include "tasks/parking_lot/lot.h"
#include "tasks/parking_lot/features.h"

namespace apprentice::tasks::parking::test_util {

inline const std::string kAssets = APPRENTICE_ASSETS_DIR "/parking_lot/";

/// A preset lot from assets/parking_lot/ (a failed load is a test failure).
inline Lot Load(const std::string& name) {
  Result<Lot> lot = LoadLot(kAssets + name + ".json");
  EXPECT_TRUE(lot.ok()) << lot.error().message;
  return *lot;
}

/// The feature weights in table order (features.h).
inline Eigen::VectorXd Weights(std::initializer_list<double> w) {
  Eigen::VectorXd v(kNumFeatures);
  int i = 0;
  for (double x : w) v[i++] = x;
  return v;
}

}  // namespace apprentice::tasks::parking::test_util
