# tasks/gridworld/: the grid, its files, drawing and the editor's document, its learning runs, the
# what-if plan (plan_worker.cpp) and the gridworld Task (session*.cpp). No GL, no ImGui.
add_library(apprentice_gridworld STATIC
  gridworld.cpp
  gridworld_draw.cpp
  gridworld_editor.cpp
  learning.cpp
  plan_worker.cpp
  session.cpp
  session_edit.cpp
  session_weights.cpp
  session_draw.cpp
  session_commands.cpp
)
target_link_libraries(apprentice_gridworld PUBLIC apprentice_task_api apprentice_engine)
apprentice_add_task(apprentice_gridworld)
