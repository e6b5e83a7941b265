# libFuzzer harnesses, one per loader and parser (docs/robustness.md). A project of its own, built
# by `./build.sh fuzz` with clang-14 into build-fuzz/: AddressSanitizer + UndefinedBehaviorSanitizer
# over the harness and the few sources each loader needs (not the whole tree: the fuzz build
# stays a few minutes on two cores).
cmake_minimum_required(VERSION 3.25)
project(ApprenticeFuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz harnesses need clang (libFuzzer): CXX=clang++-14 cmake -S fuzz -B build-fuzz")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PNG REQUIRED)
find_package(box2d REQUIRED)
find_package(Threads REQUIRED)

set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_compile_options(-O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined
                    -fno-sanitize-recover=all)
add_link_options(-fsanitize=fuzzer,address,undefined)
include_directories(${ROOT})
link_libraries(Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)

# the sources each loader needs (their closure of symbols, nothing more)
add_library(objects_engine OBJECT ${ROOT}/engine/assert.cpp ${ROOT}/engine/file_io.cpp ${ROOT}/engine/json_io.cpp
            ${ROOT}/engine/rng.cpp)
add_library(objects_gridworld OBJECT ${ROOT}/tasks/gridworld/gridworld.cpp ${ROOT}/engine/mdp.cpp)
add_library(objects_parking OBJECT ${ROOT}/tasks/parking_lot/lot.cpp ${ROOT}/tasks/parking_lot/car.cpp)
target_link_libraries(objects_parking PUBLIC box2d::box2d)
add_library(objects_terrain OBJECT ${ROOT}/tasks/terrain/terrain.cpp ${ROOT}/tasks/terrain/demonstration.cpp
            ${ROOT}/tasks/terrain/features.cpp ${ROOT}/tasks/terrain/planner.cpp ${ROOT}/tasks/terrain/quadruped.cpp)
target_link_libraries(objects_terrain PUBLIC PNG::PNG)
add_library(objects_results OBJECT ${ROOT}/engine/learners/results_io.cpp ${ROOT}/engine/policy.cpp)
add_library(objects_imitation OBJECT ${ROOT}/engine/imitation/dataset.cpp ${ROOT}/engine/imitation/policy.cpp
            ${ROOT}/engine/imitation/tabular_policy.cpp ${ROOT}/engine/imitation/linear_policy.cpp
            ${ROOT}/engine/imitation/knn_policy.cpp ${ROOT}/engine/imitation/mlp_policy.cpp
            ${ROOT}/engine/imitation/torch_trainer.cpp ${ROOT}/engine/imitation/ensemble_policy.cpp)
find_package(nanoflann REQUIRED)
target_link_libraries(objects_imitation PUBLIC nanoflann::nanoflann ${CMAKE_DL_LIBS})
find_package(EXPAT REQUIRED)
add_library(objects_routes_osm OBJECT ${ROOT}/tasks/routes/osm_import.cpp ${ROOT}/tasks/routes/graph.cpp)
target_link_libraries(objects_routes_osm PUBLIC EXPAT::EXPAT)
add_library(objects_recovery OBJECT ${ROOT}/gui/recovery_info.cpp)
add_library(objects_script OBJECT ${ROOT}/gui/script_parse.cpp ${ROOT}/tasks/command_table.cpp)

# fuzz_NAME from NAME.cpp with the object libraries it needs; its seed corpus is fuzz/corpus/NAME/
set(APPRENTICE_FUZZ_TARGETS "")
function(apprentice_fuzzer name)
  add_executable(fuzz_${name} ${name}.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE APPRENTICE_ASSETS_DIR="${ROOT}/assets")
  foreach(lib objects_engine ${ARGN})
    target_link_libraries(fuzz_${name} PRIVATE ${lib})
  endforeach()
  set(APPRENTICE_FUZZ_TARGETS ${APPRENTICE_FUZZ_TARGETS} fuzz_${name} PARENT_SCOPE)
endfunction()

apprentice_fuzzer(json_document)
apprentice_fuzzer(gridworld_scenario objects_gridworld)
apprentice_fuzzer(gridworld_demonstrations objects_gridworld)
apprentice_fuzzer(parking_lot objects_parking)
apprentice_fuzzer(parking_demonstrations objects_parking)
apprentice_fuzzer(terrain objects_terrain)
apprentice_fuzzer(terrain_demonstration objects_terrain)
apprentice_fuzzer(terrain_png objects_terrain)
apprentice_fuzzer(learning_result objects_results)
apprentice_fuzzer(script objects_script)
apprentice_fuzzer(imitation_dataset objects_imitation)
apprentice_fuzzer(imitation_policy objects_imitation)
apprentice_fuzzer(routes_osm objects_routes_osm)
apprentice_fuzzer(autosave_info objects_recovery)
add_custom_target(fuzzers DEPENDS ${APPRENTICE_FUZZ_TARGETS})
