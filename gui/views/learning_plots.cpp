#include "gui/views/learning_plots.h"

#include <imgui.h>

// Placeholder until the plots land: reserves the space and says what will be drawn there.
namespace apprentice::gui {

void FeatureSpacePlot(const char* id, const std::vector<std::string>&, const Eigen::VectorXd&,
                      const RecordList& history, int, FeatureSpaceOptions&, float height) {
  ImGui::PushID(id);
  ImGui::TextDisabled("feature space: %d iterations", static_cast<int>(history.size()));
  ImGui::Dummy(ImVec2(ImGui::GetContentRegionAvail().x, height));
  ImGui::PopID();
}

void ConvergencePlot(const char* id, const std::vector<RunSeries>& runs, int, ConvergenceOptions&,
                     float height) {
  ImGui::PushID(id);
  ImGui::TextDisabled("convergence: %d runs", static_cast<int>(runs.size()));
  ImGui::Dummy(ImVec2(ImGui::GetContentRegionAvail().x, height));
  ImGui::PopID();
}

}  // namespace apprentice::gui
