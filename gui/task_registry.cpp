#include "gui/task_registry.h"

#include <cstdlib>

#include "gui/sessions/parking_session.h"
#include "gui/sessions/terrain_session.h"
#include "tasks/command_table.h"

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

// one parser for every script number (tasks/command_table.h)
Result<double> ParseNumber(const std::string& word) { return tasks::ParseNumber(word); }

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
