# tasks/gridworld/: the grid, its files, drawing and the editor's document (engine-only
# dependencies). The workbench hosts it directly for now (gui/workspace.h).
add_library(apprentice_gridworld STATIC
  gridworld.cpp
  gridworld_draw.cpp
  gridworld_editor.cpp
  environment.cpp
)
target_link_libraries(apprentice_gridworld PUBLIC apprentice_engine)
apprentice_add_task(apprentice_gridworld)
