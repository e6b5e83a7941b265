#pragma once
// PNG files and image comparison for screenshots and golden tests (stb from Debian's libstb).

#include <string>

#include "engine/result.h"
#include "gui/platform/platform.h"

namespace apprentice::gui {

/// Writes `image` as an RGBA PNG (atomically: a temporary file, then rename).
Status WritePng(const std::string& path, const Image& image);
/// Reads a PNG as RGBA8.
Result<Image> ReadPng(const std::string& path);

/// The outcome of comparing two images of the same size.
struct ImageDiff {
  bool same_size = false;
  int64_t differing = 0;    ///< pixels whose largest channel difference exceeds the threshold
  double fraction = 0.0;    ///< differing / pixels
  int max_difference = 0;   ///< largest channel difference anywhere (0..255)
  Image diff;               ///< the actual image greyed out, differing pixels in magenta
};

/// Compares RGB channels: a pixel differs when any channel differs by more than `threshold`.
ImageDiff CompareImages(const Image& actual, const Image& expected, int threshold);

/// When two screenshots count as the same (goldens, `expect screenshot`, `apprentice image-diff`):
/// a pixel differs when a colour channel differs by more than `channel_threshold` (of 255); the
/// images differ when more than `max_fraction` of the pixels differ, or when more than
/// `max_patch_pixels` of them fall in one `patch` x `patch` square. A missing menu title or button
/// is a few hundred pixels of a megapixel (0.05 %), far under the share, but dense in one place,
/// where antialiasing noise is sparse.
struct ImageTolerance {
  int channel_threshold = 24;
  double max_fraction = 0.002;
  int patch = 48;
  int max_patch_pixels = 150;  // of 48 x 48 = 2304
};

/// The most differing pixels in any `patch` x `patch` square of a diff image (CompareImages'
/// magenta pixels), with the square's top-left corner.
int DensestPatch(const Image& diff, int patch, int* x, int* y);

/// The verdict on `actual` against `expected` under `tolerance`.
struct ImageVerdict {
  bool same = false;
  std::string message;  ///< what differs and where (also when `same`, for a log)
  ImageDiff diff;
  int patch_pixels = 0, patch_x = 0, patch_y = 0;
};
ImageVerdict JudgeImages(const Image& actual, const Image& expected, const ImageTolerance& tolerance = {});

}  // namespace apprentice::gui
