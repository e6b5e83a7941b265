# Precompiled headers for the third-party headers nearly every translation unit parses.
#
# Why: of ~220 translation units, ~180 include Eigen, ~150 nlohmann-json (through engine/json_io.h)
# and ~70 GoogleTest; parsing them is a large part of a clean build (docs/architecture.md, "Build
# time", has the figures). Two headers are built once per build tree, one for the code and one for
# the tests (with GoogleTest), and every target reuses one of them (REUSE_FROM).
#
# A translation unit still has to include what it uses: the ThreadSanitizer build (build.sh test)
# configures with APPRENTICE_PCH=OFF and the fuzz harnesses build without it, so a missing #include
# in the engine, the learners or a loader fails there. The libtorch module (apprentice_torch) defines
# _GLIBCXX_USE_CXX11_ABI for its unit and sets DISABLE_PRECOMPILE_HEADERS.
option(APPRENTICE_PCH "Precompile Eigen, nlohmann-json and GoogleTest (faster clean builds)" ON)

set(APPRENTICE_PCH_HEADERS
  <algorithm> <array> <cmath> <cstdint> <functional> <map> <memory> <optional> <span> <string>
  <string_view> <unordered_map> <utility> <vector>
  <Eigen/Core> <Eigen/Sparse> <nlohmann/json.hpp>)

# apprentice_enable_pch(): call once at the end of the top-level CMakeLists.txt
function(apprentice_enable_pch)
  if(NOT APPRENTICE_PCH)
    return()
  endif()
  add_library(apprentice_pch OBJECT ${PROJECT_SOURCE_DIR}/cmake/pch.cpp)
  target_link_libraries(apprentice_pch PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
  target_precompile_headers(apprentice_pch PRIVATE ${APPRENTICE_PCH_HEADERS})
  set(with_tests FALSE)
  if(APPRENTICE_TESTS)
    find_package(GTest 1.11 REQUIRED)  # tests/ finds it too, but its imported targets are local there
  endif()
  if(TARGET GTest::gtest)
    set(with_tests TRUE)
    add_library(apprentice_pch_tests OBJECT ${PROJECT_SOURCE_DIR}/cmake/pch.cpp)
    target_link_libraries(apprentice_pch_tests PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json
                          GTest::gtest)
    target_precompile_headers(apprentice_pch_tests PRIVATE ${APPRENTICE_PCH_HEADERS} <gtest/gtest.h>)
  endif()
  # ccache caches units that use a precompiled header only with -fpch-preprocess (and the
  # sloppiness build.sh sets); the option changes nothing else
  set(pch_flags "")
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    set(pch_flags -fpch-preprocess)
  endif()
  apprentice_collect_targets(targets ${PROJECT_SOURCE_DIR})
  foreach(target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    if(target MATCHES "^apprentice_pch")
      target_compile_options(${target} PRIVATE ${pch_flags})
      continue()
    endif()
    get_target_property(disabled ${target} DISABLE_PRECOMPILE_HEADERS)
    if(NOT type MATCHES "^(STATIC_LIBRARY|EXECUTABLE|OBJECT_LIBRARY)$" OR disabled)
      continue()
    endif()
    target_compile_options(${target} PRIVATE ${pch_flags})
    get_target_property(libraries ${target} LINK_LIBRARIES)
    if(with_tests AND libraries MATCHES "GTest::")
      target_precompile_headers(${target} REUSE_FROM apprentice_pch_tests)
    else()
      target_precompile_headers(${target} REUSE_FROM apprentice_pch)
    endif()
  endforeach()
endfunction()

# every target defined in DIR and the folders below it
function(apprentice_collect_targets out dir)
  get_property(here DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    apprentice_collect_targets(below ${sub})
    list(APPEND here ${below})
  endforeach()
  set(${out} ${here} PARENT_SCOPE)
endfunction()
