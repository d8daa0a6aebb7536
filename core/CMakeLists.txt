# core/: Qt-free geometry and the paper's solvers over Eigen. One algorithm per file pair.
# Reading and writing files is core/io/ (facegraph_io), layered on top: core includes nothing of it.
file(GLOB FACEGRAPH_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(facegraph_core STATIC ${FACEGRAPH_CORE_SOURCES})
target_include_directories(facegraph_core PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(facegraph_core
  PUBLIC Eigen3::Eigen
  PRIVATE TBB::tbb OpenSubdiv::osdCPU SuiteSparse::cholmod facegraph_warnings)
facegraph_precompile_headers(facegraph_core <Eigen/Core> <limits> ${FACEGRAPH_STD_HEADERS})

add_subdirectory(io)
