#pragma once
// A minimal line-plot renderer for the reproduction reports: axes, decade ticks on log axes, a
// title, a legend, polylines with optional error bars; written as PNG with stb_image_write. Text uses stb_easy_font.

#include <cstdint>
#include <string>
#include <vector>

#include "engine/result.h"

namespace apprentice::cli {

/// One curve. Thread contract: a value.
struct PlotSeries {
  std::string label;
  uint32_t rgb = 0x1f77b4;  ///< 0xRRGGBB
  std::vector<double> x, y;
  std::vector<double> error;  ///< optional: a bar of ± error[i] at each point (a standard error)
};

/// A whole figure. Thread contract: a value.
struct PlotSpec {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  std::vector<PlotSeries> series;
  int width = 900, height = 560;
  double y_min = 0.0, y_max = 0.0;  ///< fixed y range when y_min < y_max
  bool legend_top = false;          ///< legend in the top-right corner (else bottom right)
  bool legend_below = false;        ///< legend under the axes, the image taller by its height
};

/// Renders `spec` to a PNG file at `path`; fails when the data has no finite (positive, on log
/// axes) point or the file cannot be written.
Status WritePlotPng(const std::string& path, const PlotSpec& spec);

}  // namespace apprentice::cli
