# core/: Qt-free geometry, I/O and the paper's solvers over Eigen. One algorithm per file pair.
file(GLOB FACEGRAPH_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(facegraph_core STATIC ${FACEGRAPH_CORE_SOURCES})
target_include_directories(facegraph_core PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(facegraph_core
  PUBLIC Eigen3::Eigen
  PRIVATE TBB::tbb TinyGLTF::TinyGLTF assimp::assimp
          nlohmann_json::nlohmann_json OpenSubdiv::osdCPU facegraph_warnings)
facegraph_precompile_headers(facegraph_core <Eigen/Core> <nlohmann/json.hpp> <limits>
                             ${FACEGRAPH_STD_HEADERS})
