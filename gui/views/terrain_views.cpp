// The terrain task's side-panel tabs.

#include "gui/sessions/terrain_session.h"
#include "gui/views/view.h"

namespace apprentice::gui {

std::vector<std::unique_ptr<View>> MakeTerrainViews() {
  std::vector<std::unique_ptr<View>> views;
  views.push_back(MakeLearnerView());
  return views;
}

}  // namespace apprentice::gui
