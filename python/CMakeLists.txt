# python/: the `_facegraph` extension module (pybind11) and the pure-Python package `facegraph`
# around it, for Debian's python3 (3.11), which Debian's Blender 3.4 embeds. The package is
# assembled in BUILD/python/facegraph/ (PYTHONPATH=BUILD/python imports it); the shared graph
# library is copied beside the module, which finds it through RPATH $ORIGIN, so the folder can be
# zipped into the Blender add-on as it is.

# The python3 on PATH may be another interpreter (pyenv, no numpy); the module must load in
# Debian's, so that is the one pybind11 builds for unless the caller names another.
set(Python3_EXECUTABLE "/usr/bin/python3" CACHE FILEPATH "Python the module is built for")
set(PYTHON_EXECUTABLE "${Python3_EXECUTABLE}" CACHE FILEPATH "Python the module is built for" FORCE)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)

set(FACEGRAPH_PYTHON_PACKAGE_DIR "${CMAKE_CURRENT_BINARY_DIR}/facegraph")
file(GLOB FACEGRAPH_PYTHON_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
# NO_EXTRAS: no LTO (minutes of linking on CI for no measurable gain in a thin binding layer).
pybind11_add_module(_facegraph NO_EXTRAS ${FACEGRAPH_PYTHON_SOURCES})
target_link_libraries(_facegraph PRIVATE facegraph_nodes facegraph_graph
                      facegraph_core facegraph_io nlohmann_json::nlohmann_json facegraph_warnings)
set_target_properties(_facegraph PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${FACEGRAPH_PYTHON_PACKAGE_DIR}"
  BUILD_RPATH "$ORIGIN"
  INSTALL_RPATH "$ORIGIN")

file(GLOB FACEGRAPH_PYTHON_PACKAGE_FILES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/facegraph/*.py")
add_custom_command(TARGET _facegraph POST_BUILD
  COMMAND "${CMAKE_COMMAND}" -E copy_if_different ${FACEGRAPH_PYTHON_PACKAGE_FILES}
          "$<TARGET_FILE:facegraph_graph>" "${FACEGRAPH_PYTHON_PACKAGE_DIR}/"
  COMMENT "Assembling the facegraph Python package in ${FACEGRAPH_PYTHON_PACKAGE_DIR}"
  VERBATIM)
# The pure-Python files change without the module relinking: copy them on every build.
add_custom_target(facegraph_python ALL
  COMMAND "${CMAKE_COMMAND}" -E copy_if_different ${FACEGRAPH_PYTHON_PACKAGE_FILES}
          "${FACEGRAPH_PYTHON_PACKAGE_DIR}/"
  DEPENDS _facegraph ${FACEGRAPH_PYTHON_PACKAGE_FILES}
  VERBATIM)

# The Blender add-on zip (BUILD/blender/facegraph_blender.zip) bundles this package.
add_subdirectory("${PROJECT_SOURCE_DIR}/blender" "${PROJECT_BINARY_DIR}/blender")
