# tasks/routes/: route prediction on a road network after Ziebart et al.'s taxi-driver study
# (graph, seeded city, files, MaxEnt over routes, destination prediction, MMP, simulated
# drivers) and its Task (session*.cpp). docs/routes.md.
add_library(apprentice_routes STATIC
  graph.cpp
  graph_io.cpp
  osm_import.cpp
  path_model.cpp
  learning.cpp
  causal.cpp
  action_model.cpp
  session.cpp
  session_draw.cpp
  session_edit.cpp
  commands.cpp
)
target_link_libraries(apprentice_routes PUBLIC apprentice_task_api)
# OpenStreetMap XML (osm_import.cpp, the only file with osmium's headers): libosmium2-dev is
# header-only; its XML reader parses with expat on a thread of its own
find_package(EXPAT REQUIRED)
find_path(OSMIUM_INCLUDE_DIR osmium/version.hpp REQUIRED)
set_source_files_properties(osm_import.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
target_include_directories(apprentice_routes PRIVATE ${OSMIUM_INCLUDE_DIR})
target_link_libraries(apprentice_routes PRIVATE EXPAT::EXPAT Threads::Threads)
apprentice_add_task(apprentice_routes)
