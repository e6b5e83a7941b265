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

}  // namespace apprentice::gui
