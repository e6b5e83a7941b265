#include "gui/task_views.h"

#include <map>

#include "tasks/registry.h"

namespace apprentice::gui {

namespace {
// function-local: registrations run during static initialisation, in any order
std::map<std::string, TaskViewsFactory>& Factories() {
  static std::map<std::string, TaskViewsFactory> factories;
  return factories;
}
}  // namespace

bool RegisterTaskViews(const std::string& id, TaskViewsFactory make) {
  Factories()[id] = make;
  return true;
}

std::vector<std::unique_ptr<View>> TaskViews(const std::string& id) {
  const tasks::TaskInfo* info = tasks::FindTask(id);
  if (info && !info->make) return MakePanelViews();  // the built-in gridworld's tabs (gui/views/panels.cpp)
  auto it = Factories().find(id);
  if (it != Factories().end()) return it->second();
  std::vector<std::unique_ptr<View>> views;
  views.push_back(MakeLearnerView());
  return views;
}

}  // namespace apprentice::gui
