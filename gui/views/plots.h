#pragma once
// Plots drawn with ImDrawList (ImPlot is not packaged in Debian): labelled bar charts.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace apprentice::gui {

/// A bar per feature (`values`), with `reference` (e.g. the true weights; may be empty) drawn as
/// an outlined bar beside each; a zero line, value labels when bars are wide enough, feature
/// labels under the axis (every n-th when crowded), a y-axis with ticks and a legend.
/// Occupies the full content width and `height` pixels. ImGui calls only (UI thread).
void WeightBars(const char* id, const std::vector<std::string>& labels, const Eigen::VectorXd& values,
                const Eigen::VectorXd& reference, float height, const char* values_name,
                const char* reference_name);

}  // namespace apprentice::gui
