# core/io/: every file format (OBJ, glTF, FBX/DAE through assimp, CSV, TRC, JSON, Maya .anim), case
# folders, reports and atomic output sets. The only target that sees tinygltf, assimp and the JSON
# library's file formats; the algorithms of facegraph_core stay free of them.
file(GLOB FACEGRAPH_IO_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(facegraph_io STATIC ${FACEGRAPH_IO_SOURCES})
target_link_libraries(facegraph_io
  PUBLIC facegraph_core
  PRIVATE TBB::tbb TinyGLTF::TinyGLTF assimp::assimp nlohmann_json::nlohmann_json
          facegraph_warnings)
facegraph_precompile_headers(facegraph_io <Eigen/Core> <nlohmann/json.hpp> ${FACEGRAPH_STD_HEADERS})
