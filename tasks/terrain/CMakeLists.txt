# tasks/terrain/: height maps and their editor, the quadruped and its judge, foothold and body-path
# features, the A* body planner, hierarchical apprenticeship learning (engine-only dependencies +
# libpng), and the terrain Task (session*.cpp); views/ holds its side-panel tabs (ImGui).
find_package(PNG REQUIRED)
add_library(apprentice_terrain STATIC
  terrain.cpp
  features.cpp
  planner.cpp
  quadruped.cpp
  demonstration.cpp
  hal.cpp
  hal_learners.cpp
  presets.cpp
  session.cpp
  session_edit.cpp
  session_draw.cpp
  session_learn.cpp
  session_recovery.cpp
  session_commands.cpp
  commands.cpp
)
target_link_libraries(apprentice_terrain PUBLIC apprentice_task_api PRIVATE PNG::PNG)

if(APPRENTICE_GUI)
  add_library(apprentice_terrain_views STATIC views/terrain_views.cpp)
  target_link_libraries(apprentice_terrain_views PUBLIC apprentice_terrain apprentice_gui PRIVATE PkgConfig::IMGUI)
endif()
apprentice_add_task(apprentice_terrain VIEWS apprentice_terrain_views)
