// The parking-lot task's side-panel tabs.

#include "gui/sessions/parking_session.h"
#include "gui/views/view.h"

namespace apprentice::gui {

std::vector<std::unique_ptr<View>> MakeParkingViews() {
  std::vector<std::unique_ptr<View>> views;
  views.push_back(MakeLearnerView());
  return views;
}

}  // namespace apprentice::gui
