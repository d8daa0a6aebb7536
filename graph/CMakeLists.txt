# graph/: the dataflow framework. Knows nothing about faces; never includes core/.
file(GLOB FACEGRAPH_GRAPH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
if(FACEGRAPH_GRAPH_SOURCES)
  add_library(facegraph_graph STATIC ${FACEGRAPH_GRAPH_SOURCES})
  target_include_directories(facegraph_graph PUBLIC "${PROJECT_SOURCE_DIR}")
  target_link_libraries(facegraph_graph
    PUBLIC TBB::tbb ${CMAKE_DL_LIBS}
    PRIVATE nlohmann_json::nlohmann_json facegraph_warnings)
endif()
