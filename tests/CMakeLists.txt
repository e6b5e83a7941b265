find_package(GTest 1.11 REQUIRED)
include(GoogleTest)

# Unity builds (CMake's UNITY_BUILD): each test executable listed here compiles its files in
# batches of 8 per translation unit, so GoogleTest's and Eigen's templates are instantiated once a
# batch instead of once a file (docs/architecture.md, "CI"). A listed target's files must then not
# define the same name twice, even in an anonymous namespace: the CLI tests' shared helpers live in
# cli/cli_test_helpers.h. A file added to a listed target is batched with no new line here;
# -DAPPRENTICE_UNITY_BUILD_TESTS=OFF compiles file by file.
option(APPRENTICE_UNITY_BUILD_TESTS "Compile the test executables' files in batches (unity builds)" ON)
set(APPRENTICE_UNITY_TEST_TARGETS cli_tests engine_tests imitation_tests imitation_learner_tests task_tests
    learner_tests helicopter_tests highway_tests routes_tests)
function(apprentice_unity_tests)
  if(NOT APPRENTICE_UNITY_BUILD_TESTS)
    return()
  endif()
  foreach(target IN LISTS APPRENTICE_UNITY_TEST_TARGETS)
    if(TARGET ${target})
      set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
    endif()
  endforeach()
endfunction()
# at the end of this folder, when every target (tests/gui's too) and all its sources exist
cmake_language(DEFER CALL apprentice_unity_tests)

# engine and task tests: no GL anywhere
add_executable(engine_tests
  engine/mdp_test.cpp
  engine/solvers_test.cpp
  engine/modified_policy_iteration_test.cpp
  engine/visitation_test.cpp
  engine/linear_solve_test.cpp  # the policy systems' iterative solve against sparse LU
  engine/trajectory_test.cpp
  engine/json_io_test.cpp
  engine/file_io_test.cpp
  engine/rng_test.cpp
)
target_link_libraries(engine_tests PRIVATE apprentice_engine GTest::gtest_main)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)

# imitation data sets and policies (nanoflann stays inside apprentice_imitation; libtorch is loaded
# from the module apprentice_torch when an MLP trains)
add_executable(imitation_tests
  engine/imitation_dataset_test.cpp
  engine/imitation_policy_test.cpp
)
target_link_libraries(imitation_tests PRIVATE apprentice_imitation GTest::gtest_main)
gtest_discover_tests(imitation_tests DISCOVERY_TIMEOUT 60)

# behavioural cloning and the DAgger family: gates, Q_risk, the toy reproductions, live frames
add_executable(imitation_learner_tests
  engine/imitation/gating_test.cpp
  engine/imitation/q_risk_test.cpp
  engine/imitation/dagger_family_test.cpp
  engine/imitation/fleet_test.cpp
)
target_link_libraries(imitation_learner_tests PRIVATE apprentice_learners GTest::gtest_main)
gtest_discover_tests(imitation_learner_tests DISCOVERY_TIMEOUT 60)

add_executable(task_tests
  tasks/gridworld_test.cpp
  tasks/gridworld_files_test.cpp
  tasks/command_table_test.cpp
  tasks/gridworld_environment_test.cpp
  tasks/fleet_gridworld_test.cpp
)
target_link_libraries(task_tests PRIVATE apprentice_gridworld apprentice_task_api apprentice_learners GTest::gtest_main)
target_compile_definitions(task_tests PRIVATE APPRENTICE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(task_tests DISCOVERY_TIMEOUT 60)

# the CLI, end to end through the real executable
add_executable(cli_tests cli/cli_test.cpp cli/learn_cli_test.cpp cli/parking_cli_test.cpp cli/task_cli_test.cpp
  cli/imitate_cli_test.cpp
  cli/fleet_cli_test.cpp
  cli/shard_cli_test.cpp  # issue 18: --shard K/N and apprentice merge
  cli/robustness_cli_test.cpp)  # issue 19: bounded reads, full disks, bad UTF-8, a bare file argument
target_link_libraries(cli_tests PRIVATE apprentice_cli GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE
  APPRENTICE_EXE="$<TARGET_FILE:apprentice>"
  APPRENTICE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
add_dependencies(cli_tests apprentice)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)

# the learners: brute-force references, invariants on real runs (small worlds only)
add_executable(learner_tests
  engine/learners/min_norm_point_test.cpp
  engine/learners/abbeel_ng_test.cpp
  engine/learners/maxent_test.cpp
  engine/learners/mmp_test.cpp
  engine/learners/mwal_test.cpp
  engine/learners/tabular_planner_test.cpp
  engine/learners/registry_test.cpp
)
target_link_libraries(learner_tests PRIVATE apprentice_learners apprentice_gridworld GTest::gtest_main)
target_include_directories(learner_tests PRIVATE ${PROJECT_SOURCE_DIR})
# learned-behaviour metrics and the iteration-records CSV
target_sources(learner_tests PRIVATE engine/learners/metrics_test.cpp engine/learners/results_io_csv_test.cpp)
gtest_discover_tests(learner_tests DISCOVERY_TIMEOUT 60)

# the learner thread and the background worker (also built and run under ThreadSanitizer by ./build.sh test)
add_executable(runner_tests engine/learners/learner_runner_test.cpp engine/worker_test.cpp)  # + the background worker
target_link_libraries(runner_tests PRIVATE apprentice_learners apprentice_gridworld GTest::gtest_main)
# the workbench's keyboard person, written by the UI thread and read by the learner thread (no
# ImGui in it: it is built here so that the ThreadSanitizer run covers it)
target_sources(runner_tests PRIVATE gui/keyboard_person_test.cpp ${PROJECT_SOURCE_DIR}/gui/imitation.cpp)
target_link_libraries(runner_tests PRIVATE apprentice_task_api)
gtest_discover_tests(runner_tests DISCOVERY_TIMEOUT 60)

# the workbench: unit tests, headless screenshot tests (EGL) and a real window under Xvfb
if(APPRENTICE_GUI)
  add_subdirectory(gui)
endif()

# the parking lot: geometry, files, features, car, planner, learning (deterministic, iteration-bounded)
add_executable(parking_lot_tests
  tasks/parking_lot_test.cpp
  tasks/parking_lot_planner_test.cpp
  tasks/parking_lot_car_test.cpp
  tasks/parking_lot_hybrid_test.cpp
  tasks/parking_lot_draw_test.cpp
  tasks/parking_lot_registry_test.cpp
  tasks/parking_lot_environment_test.cpp
  tasks/parking_lot_styles_test.cpp
)
target_link_libraries(parking_lot_tests PRIVATE apprentice_parking_lot GTest::gtest_main)
target_compile_definitions(parking_lot_tests PRIVATE APPRENTICE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(parking_lot_tests DISCOVERY_TIMEOUT 60)

# the terrain and quadruped: height maps, files, features, judge, planner, hierarchical learning
find_package(PNG REQUIRED)
add_executable(terrain_tests
  tasks/terrain_map_test.cpp
  tasks/terrain_learning_test.cpp
  tasks/terrain_cli_test.cpp
)
target_link_libraries(terrain_tests PRIVATE apprentice_terrain PNG::PNG GTest::gtest_main)
target_compile_definitions(terrain_tests PRIVATE
  APPRENTICE_EXE="$<TARGET_FILE:apprentice>"
  APPRENTICE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
add_dependencies(terrain_tests apprentice)
gtest_discover_tests(terrain_tests DISCOVERY_TIMEOUT 60)

# the conformance suite: the same checks over every registered task with a factory (no GL)
add_executable(conformance_tests tasks/conformance_test.cpp tasks/conformance_checks.cpp
  tasks/limits_test.cpp)  # issue 19: the file limits of every task (docs/file-formats.md, Limits)
target_link_libraries(conformance_tests PRIVATE apprentice_tasks GTest::gtest_main)
target_include_directories(conformance_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(conformance_tests PRIVATE APPRENTICE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  APPRENTICE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# hybrid A* under AddressSanitizer plans ~20× slower: the parking learners take minutes there
gtest_discover_tests(conformance_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# the helicopter: Box2D vehicle, flight files, dynamics, DTW, reward, LQR and iLQR, keyboard flying,
# the session (its live controller, its learning worker)
add_executable(helicopter_tests tasks/helicopter_test.cpp tasks/helicopter_control_test.cpp tasks/helicopter_session_test.cpp)
target_link_libraries(helicopter_tests PRIVATE apprentice_helicopter GTest::gtest_main)
target_compile_definitions(helicopter_tests PRIVATE APPRENTICE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(helicopter_tests DISCOVERY_TIMEOUT 60)

# the highway: simulator, features, discretised MDP, styles, files, learning (Abbeel & Ng 2004 §5.2)
add_executable(highway_tests tasks/highway_test.cpp tasks/highway_learning_test.cpp)
target_link_libraries(highway_tests PRIVATE apprentice_highway GTest::gtest_main)
target_compile_definitions(highway_tests PRIVATE APPRENTICE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(highway_tests DISCOVERY_TIMEOUT 60)

# the road network: graph, files, MaxEnt over routes against path enumeration, destination
# prediction, simulated drivers and learning (Ziebart et al. 2008)
add_executable(routes_tests tasks/routes_test.cpp tasks/routes_learning_test.cpp tasks/routes_osm_test.cpp
  tasks/routes_edit_test.cpp tasks/routes_action_test.cpp)
target_link_libraries(routes_tests PRIVATE apprentice_routes GTest::gtest_main)
target_compile_definitions(routes_tests PRIVATE APPRENTICE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(routes_tests DISCOVERY_TIMEOUT 60)
