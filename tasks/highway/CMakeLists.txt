# tasks/highway/: Abbeel & Ng's highway (simulator, features, discretised MDP, the five scripted
# styles, files, learning, imitation capabilities) and its Task (session*.cpp); views/ holds its
# side-panel tabs (ImGui, workbench only).
add_library(apprentice_highway STATIC
  sim.cpp
  mdp.cpp
  drivers.cpp
  road.cpp
  planner.cpp
  learning.cpp
  environment.cpp
  session.cpp
  session_drive.cpp
  session_draw.cpp
  commands.cpp
)
target_link_libraries(apprentice_highway PUBLIC apprentice_task_api)
apprentice_add_task(apprentice_highway)
