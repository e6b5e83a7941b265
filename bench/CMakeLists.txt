find_package(benchmark REQUIRED)
add_executable(apprentice_bench solvers_bench.cpp)
target_link_libraries(apprentice_bench PRIVATE apprentice_gridworld benchmark::benchmark)
# SuiteSparse's UMFPACK, measured against the engine's solves when libsuitesparse-dev is installed
# (./build.sh bench installs it); the product does not use it (docs/solvers.md)
find_path(APPRENTICE_UMFPACK_INCLUDE umfpack.h PATH_SUFFIXES suitesparse)
find_library(APPRENTICE_UMFPACK_LIBRARY umfpack)
if(APPRENTICE_UMFPACK_INCLUDE AND APPRENTICE_UMFPACK_LIBRARY)
  target_include_directories(apprentice_bench PRIVATE ${APPRENTICE_UMFPACK_INCLUDE})
  target_link_libraries(apprentice_bench PRIVATE ${APPRENTICE_UMFPACK_LIBRARY})
  target_compile_definitions(apprentice_bench PRIVATE APPRENTICE_BENCH_UMFPACK)
endif()

add_executable(learners_bench learners_bench.cpp)
target_link_libraries(learners_bench PRIVATE apprentice_learners apprentice_gridworld benchmark::benchmark)
target_compile_definitions(learners_bench PRIVATE APPRENTICE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(parking_lot_bench parking_lot_bench.cpp)
target_link_libraries(parking_lot_bench PRIVATE apprentice_parking_lot benchmark::benchmark)
target_compile_definitions(parking_lot_bench PRIVATE APPRENTICE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")

add_executable(terrain_bench terrain_bench.cpp)
target_link_libraries(terrain_bench PRIVATE apprentice_terrain benchmark::benchmark)
target_compile_definitions(terrain_bench PRIVATE APPRENTICE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")

add_executable(imitation_bench imitation_bench.cpp)
target_link_libraries(imitation_bench PRIVATE apprentice_imitation benchmark::benchmark)
add_executable(highway_bench highway_bench.cpp)
target_link_libraries(highway_bench PRIVATE apprentice_highway benchmark::benchmark)
target_compile_definitions(highway_bench PRIVATE APPRENTICE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")

add_executable(parking_dagger_bench parking_dagger_bench.cpp)
target_link_libraries(parking_dagger_bench PRIVATE apprentice_parking_lot benchmark::benchmark)
target_compile_definitions(parking_dagger_bench PRIVATE APPRENTICE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")

add_executable(helicopter_bench helicopter_bench.cpp)
target_link_libraries(helicopter_bench PRIVATE apprentice_helicopter benchmark::benchmark)
target_compile_definitions(helicopter_bench PRIVATE APPRENTICE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")

add_executable(routes_bench routes_bench.cpp)
target_link_libraries(routes_bench PRIVATE apprentice_routes benchmark::benchmark)
target_compile_definitions(routes_bench PRIVATE APPRENTICE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
