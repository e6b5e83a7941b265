# tasks/parking_lot/: lot model, path features, Box2D car, OMPL planner, the learners' planner, and
# the parking-lot Task (session*.cpp); views/ holds its side-panel tabs (ImGui, workbench only).
find_package(box2d REQUIRED)
find_package(ompl REQUIRED)
list(GET OMPL_LIBRARIES 0 APPRENTICE_OMPL_CORE_LIB)  # libompl.so only (see TOOLCHAIN notes in docs/architecture.md)
add_library(apprentice_parking_lot STATIC
  lot.cpp
  features.cpp
  planner.cpp
  hybrid_astar.cpp
  car.cpp
  learning.cpp
  lot_draw.cpp
  style_grid.cpp
  environment.cpp
  expert.cpp
  session.cpp
  session_edit.cpp
  session_drive.cpp
  session_draw.cpp
  session_learn.cpp
  session_recovery.cpp
  session_commands.cpp
  commands.cpp
)
target_include_directories(apprentice_parking_lot SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
target_link_libraries(apprentice_parking_lot PUBLIC apprentice_task_api box2d::box2d ${APPRENTICE_OMPL_CORE_LIB})

if(APPRENTICE_GUI)
  add_library(apprentice_parking_lot_views STATIC views/parking_views.cpp)
  target_link_libraries(apprentice_parking_lot_views PUBLIC apprentice_parking_lot apprentice_gui PRIVATE PkgConfig::IMGUI)
endif()
apprentice_add_task(apprentice_parking_lot VIEWS apprentice_parking_lot_views)
