# cli/: the headless `facegraph` program. Never depends on Qt.
# facegraph_runner is the part of it the farm batch runner and the preset fuzzers reuse: preset
# loading with --set / --frames / --out, path confinement, and the run. (The face registry the
# editor and the Python module share is in nodes/.)
add_library(facegraph_runner STATIC "${CMAKE_CURRENT_SOURCE_DIR}/graph_runner.cpp"
                                    "${CMAKE_CURRENT_SOURCE_DIR}/path_policy.cpp")
target_include_directories(facegraph_runner PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(facegraph_runner PUBLIC facegraph_nodes facegraph_graph facegraph_core facegraph_io
                      PRIVATE nlohmann_json::nlohmann_json TBB::tbb facegraph_warnings)

file(GLOB FACEGRAPH_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
list(REMOVE_ITEM FACEGRAPH_CLI_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/graph_runner.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/path_policy.cpp")
# The presets compiled in for `facegraph retarget` (re-generated when a preset changes).
foreach(_name supplemental mocap)
  set(_preset "${PROJECT_SOURCE_DIR}/samples/${_name}_retarget.json")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_preset}")
  string(TOUPPER "${_name}" _upper)
  file(READ "${_preset}" FACEGRAPH_${_upper}_PRESET)
endforeach()
configure_file(embedded_presets.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/embedded_presets.cpp" @ONLY)
add_executable(facegraph ${FACEGRAPH_CLI_SOURCES} "${CMAKE_CURRENT_BINARY_DIR}/embedded_presets.cpp")
target_link_libraries(facegraph PRIVATE facegraph_runner facegraph_core facegraph_io facegraph_samples
                      CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb facegraph_warnings)
facegraph_precompile_headers(facegraph <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Core> <iostream>
                             ${FACEGRAPH_STD_HEADERS})
