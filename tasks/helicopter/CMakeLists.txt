# tasks/helicopter/: the planar helicopter (Box2D, sim.cpp only), the teacher's flights and their
# files, the scripted pilot, dynamics learning, DTW alignment, the reward and the time-varying LQR
# (Abbeel, Coates & Ng), and the helicopter Task (session*.cpp). docs/helicopter.md.
find_package(box2d REQUIRED)
add_library(apprentice_helicopter STATIC
  sim.cpp
  flights.cpp
  pilot.cpp
  model.cpp
  align.cpp
  control.cpp
  ilqr.cpp
  feature_matching.cpp
  learning.cpp
  environment.cpp
  session.cpp
  session_draw.cpp
  commands.cpp
)
target_link_libraries(apprentice_helicopter PUBLIC apprentice_task_api PRIVATE box2d::box2d)
apprentice_add_task(apprentice_helicopter)
