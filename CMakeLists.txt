cmake_minimum_required(VERSION 3.25)
project(facegraph VERSION 0.1.0 DESCRIPTION "Facial retargeting with supplemental blendshapes"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FACEGRAPH_BUILD_UI "Build the Qt6 node editor (ui/)" ON)
option(FACEGRAPH_BUILD_TESTS "Build the GoogleTest suites (tests/)" ON)
option(FACEGRAPH_BUILD_BENCH "Build the Google Benchmark programs (bench/)" ON)
option(FACEGRAPH_BUILD_PYTHON "Build the Python module for the Blender add-on (python/)" ON)
option(FACEGRAPH_BUILD_FUZZ "Build the libFuzzer targets (fuzz/; needs clang)" OFF)
set(FACEGRAPH_SANITIZE "" CACHE STRING "Sanitizers to build with: '', 'address;undefined' or 'thread'")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # ccache caches files built with a precompiled header only with these sloppiness settings.
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CMAKE_COMMAND}" -E env
      "CCACHE_SLOPPINESS=pch_defines,time_macros"
      "${CCACHE_PROGRAM}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(FacegraphDependencies)
include(FacegraphTargets)

# Shared data from outside the repository (../shared/data): tests skip where it is absent.
set(FACEGRAPH_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data"
    CACHE PATH "Folder holding ict-face/ and performance/ (optional)")

# Layering (one-way): core and graph are independent foundations, nodes binds them, samples
# builds on core, cli and ui sit on top.
add_subdirectory(core)
add_subdirectory(graph)
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/nodes/CMakeLists.txt")
  add_subdirectory(nodes)
endif()
add_subdirectory(samples)
add_subdirectory(cli)
if(FACEGRAPH_BUILD_UI AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/ui/CMakeLists.txt")
  add_subdirectory(ui)
endif()
if(FACEGRAPH_BUILD_PYTHON AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt")
  add_subdirectory(python)
endif()
if(FACEGRAPH_BUILD_FUZZ AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt")
  add_subdirectory(fuzz)
endif()
if(FACEGRAPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FACEGRAPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
