# tasks/gridworld/: the grid, its files, drawing and the editor's document, its learning runs, the
# what-if plan (plan_worker.cpp) and the gridworld Task (session*.cpp): no GL, no ImGui; views/ holds its
# side-panel tabs, View-menu items and scene overlay (ImGui, workbench only).
add_library(apprentice_gridworld STATIC
  gridworld.cpp
  gridworld_draw.cpp
  gridworld_editor.cpp
  environment.cpp
  learning.cpp
  plan_worker.cpp
  session.cpp
  session_edit.cpp
  session_weights.cpp
  session_draw.cpp
  session_commands.cpp
  session_imitation.cpp
)
target_link_libraries(apprentice_gridworld PUBLIC apprentice_task_api apprentice_engine)

if(APPRENTICE_GUI)
  add_library(apprentice_gridworld_views STATIC views/gridworld_views.cpp views/gridworld_scene.cpp)
  target_link_libraries(apprentice_gridworld_views PUBLIC apprentice_gridworld apprentice_gui PRIVATE PkgConfig::IMGUI)
endif()
apprentice_add_task(apprentice_gridworld VIEWS apprentice_gridworld_views)
