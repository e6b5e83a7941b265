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
include(cmake/precompiled_headers.cmake)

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
  engine/file_io.cpp
  engine/json_io.cpp
  engine/mdp.cpp
  engine/policy.cpp
  engine/rng.cpp
  engine/solvers.cpp
  engine/policy_iteration.cpp
  engine/modified_policy_iteration.cpp
  engine/trajectory.cpp
  engine/visitation.cpp
  engine/linear_solve.cpp
)
target_include_directories(apprentice_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(apprentice_engine PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)

# engine/learners/: the learners (Abbeel & Ng, MWAL, MMP, MaxEnt); engine-only dependencies
add_library(apprentice_learners STATIC
  engine/learners/learner.cpp
  engine/learners/learner_runner.cpp
  engine/learners/min_norm_point.cpp
  engine/learners/tabular_planner.cpp
  engine/learners/abbeel_ng.cpp
  engine/learners/results_io.cpp
  engine/learners/maxent.cpp
  engine/learners/mmp.cpp
  engine/learners/mwal.cpp
  engine/learners/metrics.cpp
  engine/learners/registry.cpp
  engine/learners/run.cpp
  engine/learners/explain.cpp
)
target_link_libraries(apprentice_learners PUBLIC apprentice_engine)

# engine/imitation/: datasets and the policies imitation learners train (docs/imitation.md).
# nanoflann is private: its headers stay in knn_policy.cpp. libtorch is not linked at all: the MLP's
# training lives in the MODULE apprentice_torch (torch_module.cpp), dlopen'ed on first use by
# torch_trainer.cpp, because linking libtorch costs every process ≈ 0.6 s of start-up
# (engine/imitation/torch_trainer.h).
find_package(nanoflann REQUIRED)
find_package(Torch REQUIRED)
add_library(apprentice_imitation STATIC
  engine/imitation/dataset.cpp
  engine/imitation/policy.cpp
  engine/imitation/tabular_policy.cpp
  engine/imitation/linear_policy.cpp
  engine/imitation/knn_policy.cpp
  engine/imitation/mlp_policy.cpp
  engine/imitation/torch_trainer.cpp
  engine/imitation/ensemble_policy.cpp
)
target_link_libraries(apprentice_imitation PUBLIC apprentice_engine ${CMAKE_DL_LIBS} PRIVATE nanoflann::nanoflann)

# The module sits beside the executable (and the build tree's path is compiled in, for the tests
# and benchmarks in sub-folders); it links libtorch and nothing of Apprentice's.
add_library(apprentice_torch MODULE engine/imitation/torch_module.cpp)
target_include_directories(apprentice_torch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(apprentice_torch PRIVATE ${TORCH_LIBRARIES})
set_target_properties(apprentice_torch PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
  CXX_VISIBILITY_PRESET hidden
  # libtorch defines _GLIBCXX_USE_CXX11_ABI on the command line, which the precompiled header
  # (cmake/precompiled_headers.cmake) was not built with: GCC would refuse it
  DISABLE_PRECOMPILE_HEADERS ON)
target_compile_definitions(apprentice_imitation PRIVATE APPRENTICE_TORCH_MODULE_DIR="${CMAKE_BINARY_DIR}")
# whoever links the policies can train an MLP, so building them builds the module too
add_dependencies(apprentice_imitation apprentice_torch)

# engine/imitation/: behavioural cloning and the DAgger family (dagger_family.h), their roll-out
# core, gates, Q_risk critic, scripted person and the compounding-error toy; they register in
# DefaultRegistry (registry.cpp), so they belong to apprentice_learners, over the policies of
# apprentice_imitation
target_sources(apprentice_learners PRIVATE
  engine/imitation/gating.cpp
  engine/imitation/q_risk.cpp
  engine/imitation/rollout.cpp
  engine/imitation/dagger_family.cpp
  engine/imitation/gated_learners.cpp
  engine/imitation/imitation_registry.cpp
  engine/imitation/scripted_person.cpp
  engine/imitation/toy_chain.cpp
  engine/imitation/memory_game.cpp
  engine/imitation/fleet.cpp
  engine/imitation/fleet_learner.cpp
  engine/imitation/fleet_person.cpp
  engine/imitation/fleet_metrics.cpp
  engine/imitation/fleet_worker.cpp
)
target_link_libraries(apprentice_learners PUBLIC apprentice_imitation)

# tasks/: the Task interface, one folder per task (each with its own CMakeLists.txt), the registry
add_subdirectory(tasks)

# the one executable: batch subcommands always (the general ones in cli/, each task's from its
# folder through tasks/registry.h); the workbench when APPRENTICE_GUI is on
add_library(apprentice_cli STATIC
  cli/commands.cpp
  cli/learn_commands.cpp
  cli/reproduce_command.cpp
  cli/sweep_shard.cpp
  cli/imitate_command.cpp
  cli/fleet_command.cpp
  cli/task_commands.cpp
  cli/png_plot.cpp
)
target_link_libraries(apprentice_cli PUBLIC apprentice_tasks)
add_executable(apprentice cli/main.cpp)
target_link_libraries(apprentice PRIVATE apprentice_cli)

if(APPRENTICE_GUI)
  # gui/CMakeLists.txt defines the library apprentice_gui (platform layer, renderer, views)
  add_subdirectory(gui)
  target_link_libraries(apprentice PRIVATE apprentice_workbench)
  target_compile_definitions(apprentice PRIVATE APPRENTICE_WITH_GUI=1)
endif()

if(APPRENTICE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(APPRENTICE_BENCHMARKS)
  add_subdirectory(bench)
endif()

# after every target exists: they reuse the precompiled headers (cmake/precompiled_headers.cmake)
apprentice_enable_pch()
