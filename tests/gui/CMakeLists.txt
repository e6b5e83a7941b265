# Workbench tests. Unit tests need no GL; the headless and window tests run the real executable
# (EGL off-screen, and GLFW under xvfb-run) and compare screenshots with tests/golden/*.png.
add_executable(gui_unit_tests editor_test.cpp gui_unit_test.cpp views_smoke_test.cpp learning_test.cpp)
target_link_libraries(gui_unit_tests PRIVATE apprentice_gui PkgConfig::IMGUI GTest::gtest_main)
gtest_discover_tests(gui_unit_tests DISCOVERY_TIMEOUT 60)

add_executable(gui_headless_tests headless_test.cpp)
target_link_libraries(gui_headless_tests PRIVATE apprentice_gui GTest::gtest_main)
target_compile_definitions(gui_headless_tests PRIVATE
  APPRENTICE_EXE="$<TARGET_FILE:apprentice>"
  APPRENTICE_TEST_SCRIPTS="${CMAKE_CURRENT_SOURCE_DIR}/scripts"
  APPRENTICE_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/golden"
  APPRENTICE_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out")
add_dependencies(gui_headless_tests apprentice)
gtest_discover_tests(gui_headless_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
