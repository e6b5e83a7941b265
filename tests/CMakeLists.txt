find_package(GTest 1.11 REQUIRED)
include(GoogleTest)

# engine and task tests: no GL anywhere
add_executable(engine_tests
  engine/mdp_test.cpp
  engine/solvers_test.cpp
  engine/visitation_test.cpp
  engine/trajectory_test.cpp
  engine/json_io_test.cpp
  engine/rng_test.cpp
)
target_link_libraries(engine_tests PRIVATE apprentice_engine GTest::gtest_main)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)

add_executable(task_tests
  tasks/gridworld_test.cpp
  tasks/gridworld_files_test.cpp
)
target_link_libraries(task_tests PRIVATE apprentice_tasks GTest::gtest_main)
target_compile_definitions(task_tests PRIVATE APPRENTICE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(task_tests DISCOVERY_TIMEOUT 60)

# the CLI, end to end through the real executable
add_executable(cli_tests cli/cli_test.cpp)
target_link_libraries(cli_tests PRIVATE apprentice_cli GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE
  APPRENTICE_EXE="$<TARGET_FILE:apprentice>"
  APPRENTICE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
add_dependencies(cli_tests apprentice)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)

# the workbench: unit tests, headless screenshot tests (EGL) and a real window under Xvfb
if(APPRENTICE_GUI)
  add_subdirectory(gui)
endif()
