# samples/: the procedural face generator (a library; `facegraph sample` is its program) and the
# ready graph presets.
file(GLOB FACEGRAPH_SAMPLES_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
if(FACEGRAPH_SAMPLES_SOURCES)
  add_library(facegraph_samples STATIC ${FACEGRAPH_SAMPLES_SOURCES})
  target_include_directories(facegraph_samples PUBLIC "${PROJECT_SOURCE_DIR}")
  target_link_libraries(facegraph_samples PUBLIC facegraph_core facegraph_io
    PRIVATE nlohmann_json::nlohmann_json facegraph_warnings)
endif()
