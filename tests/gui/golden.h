#pragma once
// Screenshot comparison against tests/golden, shared by the headless tests (GoogleTest only).
//
// Tolerance: a pixel differs when a colour channel differs by more than kChannelThreshold (of 255);
// a screenshot fails when more than kMaxDifferingFraction of its pixels differ. On failure the
// actual image and a diff image (<name>.diff.png: differing pixels magenta) are left beside the
// actual one. APPRENTICE_UPDATE_GOLDENS=1 copies actual screenshots that no longer match over
// the goldens (so differences within tolerance cause no churn).

#include <string>

namespace apprentice::gui::testing {

inline constexpr int kChannelThreshold = 24;
inline constexpr double kMaxDifferingFraction = 0.002;

/// Compares the PNG at `actual_path` with `<golden_dir>/<name>.png` (GoogleTest failures).
void ExpectMatchesGolden(const std::string& actual_path, const std::string& golden_dir, const std::string& name);

}  // namespace apprentice::gui::testing
