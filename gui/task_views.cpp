#include "gui/task_views.h"

#include <map>


namespace apprentice::gui {

namespace {
// function-local: registrations run during static initialisation, in any order
std::map<std::string, TaskViewsFactory>& Factories() {
  static std::map<std::string, TaskViewsFactory> factories;
  return factories;
}
std::map<std::string, TaskSceneOverlay>& SceneOverlays() {
  static std::map<std::string, TaskSceneOverlay> overlays;
  return overlays;
}
std::map<std::string, TaskViewMenu>& Menus() {
  static std::map<std::string, TaskViewMenu> menus;
  return menus;
}
}  // namespace

bool RegisterTaskSceneOverlay(const std::string& id, TaskSceneOverlay draw) {
  SceneOverlays()[id] = draw;
  return true;
}

TaskSceneOverlay FindTaskSceneOverlay(const std::string& id) {
  auto it = SceneOverlays().find(id);
  return it == SceneOverlays().end() ? nullptr : it->second;
}

bool RegisterTaskViewMenu(const std::string& id, TaskViewMenu menu) {
  Menus()[id] = menu;
  return true;
}

TaskViewMenu FindTaskViewMenu(const std::string& id) {
  auto it = Menus().find(id);
  return it == Menus().end() ? nullptr : it->second;
}

bool RegisterTaskViews(const std::string& id, TaskViewsFactory make) {
  Factories()[id] = make;
  return true;
}

std::vector<std::unique_ptr<View>> TaskViews(const std::string& id) {
  auto it = Factories().find(id);
  if (it != Factories().end()) return it->second();
  std::vector<std::unique_ptr<View>> views;
  views.push_back(MakeLearnerView());
  return views;
}

}  // namespace apprentice::gui
