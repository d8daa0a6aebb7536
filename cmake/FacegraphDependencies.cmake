# Every third-party dependency is found here, once. All come from Debian's packages
# (scripts/debian-packages.txt lists them).

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(TinyGLTF REQUIRED CONFIG)
find_package(assimp REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)

# A library without a usable CMake config, imported by hand as TARGET from HEADER and LIBRARY
# (extra arguments: PATH_SUFFIXES for the header).
function(facegraph_import_library target header library)
  string(MAKE_C_IDENTIFIER "${target}" _id)
  find_path(${_id}_INCLUDE_DIR "${header}" PATH_SUFFIXES ${ARGN} REQUIRED)
  find_library(${_id}_LIBRARY NAMES "${library}" REQUIRED)
  if(NOT TARGET ${target})
    add_library(${target} UNKNOWN IMPORTED GLOBAL)
    set_target_properties(${target} PROPERTIES
      IMPORTED_LOCATION "${${_id}_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${${_id}_INCLUDE_DIR}")
  endif()
endfunction()

# OpenSubdiv: Debian 12's OpenSubdivConfig.cmake names static libraries it does not ship.
facegraph_import_library(OpenSubdiv::osdCPU opensubdiv/far/topologyRefiner.h osdCPU)
# CHOLMOD (SuiteSparse) factors the shell and harmonic systems; SuiteSparse 5 ships no CMake
# config.
facegraph_import_library(SuiteSparse::cholmod cholmod.h cholmod suitesparse)

if(FACEGRAPH_BUILD_TESTS)
  find_package(GTest REQUIRED CONFIG)
  include(GoogleTest)
endif()
if(FACEGRAPH_BUILD_BENCH)
  find_package(benchmark REQUIRED CONFIG)
endif()
if(FACEGRAPH_BUILD_UI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Charts Test)
endif()
