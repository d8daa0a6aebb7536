# cli/: the headless `facegraph` program. Never depends on Qt.
file(GLOB FACEGRAPH_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(facegraph ${FACEGRAPH_CLI_SOURCES})
target_link_libraries(facegraph PRIVATE facegraph_core facegraph_samples CLI11::CLI11
                      nlohmann_json::nlohmann_json facegraph_warnings)
if(TARGET facegraph_nodes)
  target_link_libraries(facegraph PRIVATE facegraph_nodes facegraph_graph TBB::tbb)
endif()
