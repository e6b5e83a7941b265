cmake_minimum_required(VERSION 3.25)
project(Apprentice VERSION 0.1.0 DESCRIPTION "A workbench for learning from demonstration" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(APPRENTICE_GUI "Build the workbench (GLFW window, EGL headless, Dear ImGui)" ON)
option(APPRENTICE_TESTS "Build the tests" ON)
option(APPRENTICE_BENCHMARKS "Build the benchmarks (Google Benchmark)" ON)
option(APPRENTICE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(APPRENTICE_TSAN "Build with ThreadSanitizer (for the learner-thread tests)" OFF)

add_compile_options(-Wall -Wextra)
if(APPRENTICE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(APPRENTICE_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)

# engine/: mathematics only (Eigen, nlohmann-json); never GL, ImGui, Box2D or OMPL
add_library(apprentice_engine STATIC
  engine/assert.cpp
  engine/json_io.cpp
  engine/mdp.cpp
  engine/policy.cpp
  engine/rng.cpp
  engine/solvers.cpp
  engine/trajectory.cpp
  engine/visitation.cpp
)
target_include_directories(apprentice_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(apprentice_engine PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)

# engine/learners/: the learners (Abbeel & Ng, MWAL, MMP, MaxEnt); engine-only dependencies
add_library(apprentice_learners STATIC
  engine/learners/learner.cpp
  engine/learners/learner_runner.cpp
  engine/learners/min_norm_point.cpp
  engine/learners/linear_solve.cpp
  engine/learners/tabular_planner.cpp
  engine/learners/abbeel_ng.cpp
  engine/learners/results_io.cpp
  engine/learners/maxent.cpp
  engine/learners/mmp.cpp
  engine/learners/mwal.cpp
  engine/learners/metrics.cpp
  engine/learners/registry.cpp
)
target_link_libraries(apprentice_learners PUBLIC apprentice_engine)

# tasks/: one folder per task, depending on engine/
add_library(apprentice_tasks STATIC
  tasks/command_table.cpp
  tasks/gridworld/gridworld.cpp
  tasks/gridworld/gridworld_draw.cpp
  tasks/gridworld/gridworld_editor.cpp
)
target_link_libraries(apprentice_tasks PUBLIC apprentice_engine)

# tasks/parking_lot/: lot model, path features, Box2D car, OMPL planner, the learners' planner
find_package(box2d REQUIRED)
find_package(ompl REQUIRED)
list(GET OMPL_LIBRARIES 0 APPRENTICE_OMPL_CORE_LIB)  # libompl.so only (see ../shared/TOOLCHAIN.md §3)
add_library(apprentice_parking_lot STATIC
  tasks/parking_lot/lot.cpp
  tasks/parking_lot/features.cpp
  tasks/parking_lot/planner.cpp
  tasks/parking_lot/hybrid_astar.cpp
  tasks/parking_lot/car.cpp
  tasks/parking_lot/learning.cpp
  tasks/parking_lot/lot_draw.cpp
)
target_include_directories(apprentice_parking_lot SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
target_link_libraries(apprentice_parking_lot PUBLIC apprentice_learners box2d::box2d ${APPRENTICE_OMPL_CORE_LIB})

# tasks/terrain/: height maps and their editor, the quadruped and its judge, foothold and body-path
# features, the A* body planner, hierarchical apprenticeship learning (engine-only dependencies + libpng)
find_package(PNG REQUIRED)
add_library(apprentice_terrain STATIC
  tasks/terrain/terrain.cpp
  tasks/terrain/features.cpp
  tasks/terrain/planner.cpp
  tasks/terrain/quadruped.cpp
  tasks/terrain/demonstration.cpp
  tasks/terrain/hal.cpp
  tasks/terrain/presets.cpp
)
target_link_libraries(apprentice_terrain PUBLIC apprentice_learners PRIVATE PNG::PNG)

# the one executable: batch subcommands always; the workbench when APPRENTICE_GUI is on
add_library(apprentice_cli STATIC
  cli/args.cpp
  cli/commands.cpp
  cli/learn_commands.cpp
  cli/png_plot.cpp
  cli/parking_commands.cpp
  cli/terrain_commands.cpp
)
target_link_libraries(apprentice_cli PUBLIC apprentice_tasks apprentice_learners apprentice_parking_lot apprentice_terrain)
add_executable(apprentice cli/main.cpp)
target_link_libraries(apprentice PRIVATE apprentice_cli)

if(APPRENTICE_GUI)
  # gui/CMakeLists.txt defines the library apprentice_gui (platform layer, renderer, views)
  add_subdirectory(gui)
  target_link_libraries(apprentice PRIVATE apprentice_gui)
  target_compile_definitions(apprentice PRIVATE APPRENTICE_WITH_GUI=1)
endif()

if(APPRENTICE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(APPRENTICE_BENCHMARKS)
  add_subdirectory(bench)
endif()
