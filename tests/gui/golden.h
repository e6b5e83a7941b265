#pragma once
// Screenshot comparison against tests/golden, shared by the headless tests (GoogleTest only).
//
// Tolerance: a pixel differs when a colour channel differs by more than kChannelThreshold (of 255);
// a screenshot fails when more than kMaxDifferingFraction of its pixels differ, or when more than
// kMaxPatchPixels of them fall in one kPatch x kPatch square: a missing menu title or button is a
// few hundred pixels of a megapixel (0.05 %), far under the share, but dense in one place, where
// antialiasing noise is sparse. On failure the
// actual image and a diff image (<name>.diff.png: differing pixels magenta) are left beside the
// actual one. APPRENTICE_UPDATE_GOLDENS=1 copies actual screenshots that no longer match over
// the goldens (so differences within tolerance cause no churn).

#include <string>

#include "gui/image_io.h"
#include "gui/platform/platform.h"

namespace apprentice::gui::testing {

// the rule is gui::JudgeImages with the default gui::ImageTolerance (gui/image_io.h)
inline constexpr int kChannelThreshold = ImageTolerance{}.channel_threshold;
inline constexpr double kMaxDifferingFraction = ImageTolerance{}.max_fraction;
inline constexpr int kPatch = ImageTolerance{}.patch;
inline constexpr int kMaxPatchPixels = ImageTolerance{}.max_patch_pixels;

/// The most differing pixels in any kPatch x kPatch square of a diff image (CompareImages' magenta
/// pixels), with the square's top-left corner.
inline int DensestPatch(const Image& diff, int* x, int* y) { return gui::DensestPatch(diff, kPatch, x, y); }

/// Compares the PNG at `actual_path` with `<golden_dir>/<name>.png` (GoogleTest failures).
void ExpectMatchesGolden(const std::string& actual_path, const std::string& golden_dir, const std::string& name);

}  // namespace apprentice::gui::testing
