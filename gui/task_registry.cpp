#include "gui/task_registry.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "gui/sessions/parking_session.h"
#include "gui/sessions/terrain_session.h"

namespace apprentice::gui {

const std::vector<TaskInfo>& Tasks() {
  static const std::vector<TaskInfo> kTasks = {
      {"gridworld", "Gridworld (Abbeel & Ng navigation)", nullptr, &MakePanelViews},
      {"parking-lot", "Parking lot (driving styles)", &MakeParkingSession, &MakeParkingViews},
      {"terrain", "Terrain and quadruped (hierarchical)", &MakeTerrainSession, &MakeTerrainViews},
  };
  return kTasks;
}

const TaskInfo* FindTask(const std::string& id) {
  for (const TaskInfo& t : Tasks())
    if (t.id == id) return &t;
  return nullptr;
}

Result<double> ParseNumber(const std::string& word) {
  try {
    size_t used = 0;
    const double v = std::stod(word, &used);
    if (used != word.size() || !std::isfinite(v)) throw std::invalid_argument(word);
    return v;
  } catch (...) {
    return Error{"expected a number, got \"" + word + "\""};
  }
}

std::string AssetPath(const std::string& relative) {
  const char* env = std::getenv("APPRENTICE_ASSETS");
  const std::string dir = env && *env ? env : APPRENTICE_ASSETS_DIR;
  return dir + "/" + relative;
}

std::string TaskIds() {
  std::string ids;
  for (const TaskInfo& t : Tasks()) ids += (ids.empty() ? "" : ", ") + t.id;
  return ids;
}

}  // namespace apprentice::gui
