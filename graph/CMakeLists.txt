# graph/: the dataflow framework. Knows nothing about faces; never includes core/.
# A shared library so that plugins (FACEGRAPH_PLUGIN_PATH) and the host resolve the same
# Registry, Node and Value code instead of each carrying a private copy.
file(GLOB FACEGRAPH_GRAPH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
if(FACEGRAPH_GRAPH_SOURCES)
  add_library(facegraph_graph SHARED ${FACEGRAPH_GRAPH_SOURCES})
  target_include_directories(facegraph_graph PUBLIC "${PROJECT_SOURCE_DIR}")
  target_link_libraries(facegraph_graph
    PUBLIC TBB::tbb ${CMAKE_DL_LIBS}
    PRIVATE nlohmann_json::nlohmann_json facegraph_warnings)
endif()
