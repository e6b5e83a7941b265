#include "gui/image_io.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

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

}  // namespace apprentice::gui
