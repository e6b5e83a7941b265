#include "gui/image_io.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/file_io.h"

namespace apprentice::gui {

namespace {
void AppendBytes(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<size_t>(size));
}
}  // namespace

Status WritePng(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 || image.rgba.size() != static_cast<size_t>(image.width) * image.height * 4)
    return Error{engine::SanitizeUtf8(path) + ": cannot write: empty image"};
  // encoded in memory, then written atomically: a full disk leaves the old file, never a truncated one
  std::string png;
  if (!stbi_write_png_to_func(AppendBytes, &png, image.width, image.height, 4, image.rgba.data(), image.width * 4))
    return Error{engine::SanitizeUtf8(path) + ": PNG encoding failed"};
  return engine::WriteFileAtomic(path, png);
}

Result<Image> ReadPng(const std::string& path) {
  Result<std::string> bytes = engine::ReadFileBounded(path);
  if (!bytes) return bytes.error();
  int w = 0, h = 0, channels = 0;
  unsigned char* data = stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(bytes->data()),
                                              static_cast<int>(bytes->size()), &w, &h, &channels, 4);  // <= kMaxFileBytes
  if (!data) return Error{"cannot read PNG " + engine::SanitizeUtf8(path) + ": " + (stbi_failure_reason() ? stbi_failure_reason() : "?")};
  Image image;
  image.width = w;
  image.height = h;
  image.rgba.assign(data, data + static_cast<size_t>(w) * h * 4);
  stbi_image_free(data);
  return image;
}

ImageDiff CompareImages(const Image& actual, const Image& expected, int threshold) {
  ImageDiff d;
  d.same_size = actual.width == expected.width && actual.height == expected.height &&
                actual.rgba.size() == expected.rgba.size();
  if (!d.same_size) {
    d.fraction = 1.0;
    return d;
  }
  d.diff.width = actual.width;
  d.diff.height = actual.height;
  d.diff.rgba.resize(actual.rgba.size());
  const size_t pixels = static_cast<size_t>(actual.width) * actual.height;
  for (size_t p = 0; p < pixels; ++p) {
    int worst = 0;
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(int(actual.rgba[p * 4 + c]) - int(expected.rgba[p * 4 + c])));
    d.max_difference = std::max(d.max_difference, worst);
    uint8_t* out = &d.diff.rgba[p * 4];
    if (worst > threshold) {
      ++d.differing;
      out[0] = 255, out[1] = 0, out[2] = 255;
    } else {
      const int grey = (actual.rgba[p * 4] + actual.rgba[p * 4 + 1] + actual.rgba[p * 4 + 2]) / 3;
      out[0] = out[1] = out[2] = static_cast<uint8_t>(128 + grey / 2);
    }
    out[3] = 255;
  }
  d.fraction = pixels ? static_cast<double>(d.differing) / pixels : 0.0;
  return d;
}

int DensestPatch(const Image& diff, int patch, int* best_x, int* best_y) {
  // a summed-area table of differing pixels (magenta: full red, no green; the rest is grey)
  const int w = diff.width, h = diff.height;
  std::vector<int> sum(static_cast<size_t>(w + 1) * (h + 1), 0);
  auto at = [&](int x, int y) -> int& { return sum[static_cast<size_t>(y) * (w + 1) + x]; };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const uint8_t* p = &diff.rgba[(static_cast<size_t>(y) * w + x) * 4];
      at(x + 1, y + 1) = (p[0] == 255 && p[1] == 0) + at(x, y + 1) + at(x + 1, y) - at(x, y);
    }
  int best = 0;
  *best_x = *best_y = 0;
  const int k = std::min({patch, w, h});
  for (int y = 0; y + k <= h; y += 4)
    for (int x = 0; x + k <= w; x += 4) {
      const int n = at(x + k, y + k) - at(x, y + k) - at(x + k, y) + at(x, y);
      if (n > best) best = n, *best_x = x, *best_y = y;
    }
  return best;
}

ImageVerdict JudgeImages(const Image& actual, const Image& expected, const ImageTolerance& t) {
  ImageVerdict v;
  v.diff = CompareImages(actual, expected, t.channel_threshold);
  if (!v.diff.same_size) {
    v.message = "sizes differ: " + std::to_string(actual.width) + "x" + std::to_string(actual.height) + " against " +
                std::to_string(expected.width) + "x" + std::to_string(expected.height);
    return v;
  }
  v.patch_pixels = DensestPatch(v.diff.diff, t.patch, &v.patch_x, &v.patch_y);
  v.same = v.diff.fraction <= t.max_fraction && v.patch_pixels <= t.max_patch_pixels;
  char text[400];
  std::snprintf(text, sizeof text,
                "%lld pixels (%.3f %%) differ by more than %d (max %d), allowed %.3f %%; %d of them in the %d-px square at "
                "(%d, %d), allowed %d",
                static_cast<long long>(v.diff.differing), v.diff.fraction * 100, t.channel_threshold, v.diff.max_difference,
                t.max_fraction * 100, v.patch_pixels, t.patch, v.patch_x, v.patch_y, t.max_patch_pixels);
  v.message = text;
  return v;
}

}  // namespace apprentice::gui
