# nodes/: thin node types over core/ and core/io/ for the graph/ engine, registered as the
# built-in plugin.
file(GLOB FACEGRAPH_NODES_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(facegraph_nodes STATIC ${FACEGRAPH_NODES_SOURCES})
target_include_directories(facegraph_nodes PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(facegraph_nodes
  PUBLIC facegraph_core facegraph_io facegraph_graph
  PRIVATE facegraph_warnings)
facegraph_precompile_headers(facegraph_nodes <Eigen/Core> ${FACEGRAPH_STD_HEADERS})
