# Project-wide compile settings and helpers for declaring libraries, tests and benchmarks.

add_library(facegraph_warnings INTERFACE)
target_compile_options(facegraph_warnings INTERFACE -Wall -Wextra -Wpedantic)

if(FACEGRAPH_SANITIZE)
  string(REPLACE ";" "," _fg_sanitizers "${FACEGRAPH_SANITIZE}")
  add_compile_options(-fsanitize=${_fg_sanitizers} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_fg_sanitizers})
endif()

# Precompiled headers: the heavy headers most files of a target include (Eigen, JSON, CLI11, the
# standard library) parsed once per target instead of once per file, about a third of a file's
# compile time. Off to check that every file includes what it uses.
option(FACEGRAPH_PRECOMPILED_HEADERS "Precompile the headers each target's files share" ON)
function(facegraph_precompile_headers target)
  if(FACEGRAPH_PRECOMPILED_HEADERS)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()
set(FACEGRAPH_STD_HEADERS <algorithm> <cmath> <filesystem> <functional> <map> <memory>
    <optional> <set> <sstream> <string> <vector>)

# Test programs' own code is assertions and set-up; the algorithms they call are in the libraries,
# built at the build type's optimisation. -O1 there compiles a test file about a third faster
# (the CI build compiles ~70 of them twice, Release and sanitizers) and changes no result.
set(FACEGRAPH_TEST_OPTIMIZE "$<$<CONFIG:Release>:-O1>")

# The headers nearly every test file parses (GoogleTest, Eigen's core, JSON, the standard library)
# precompiled once for all of them, by a program of their own whose flags the tests share
# (GCC and clang only accept a precompiled header built with the same optimisation, PIC mode and
# macros). Off for the editor's tests, whose Qt flags differ.
set(FACEGRAPH_TEST_HEADERS <gtest/gtest.h> <Eigen/Core> <nlohmann/json.hpp> <chrono> <fstream>
    <random> <thread> ${FACEGRAPH_STD_HEADERS})

function(facegraph_test_target_defaults name)
  # Eigen and JSON for every test: the precompiled set includes them, and a compiler that
  # rejects the precompiled file falls back to reading the headers themselves.
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gmock Eigen3::Eigen
                        nlohmann_json::nlohmann_json facegraph_warnings)
  target_compile_definitions(${name} PRIVATE
    FACEGRAPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FACEGRAPH_BINARY_DIR="${PROJECT_BINARY_DIR}"
    FACEGRAPH_DATA_DIR="${FACEGRAPH_DATA_DIR}")
  target_compile_options(${name} PRIVATE ${FACEGRAPH_TEST_OPTIMIZE})
endfunction()

# Called by tests/CMakeLists.txt, once FACEGRAPH_DATA_DIR (one of the shared macros) is set.
function(facegraph_add_test_headers_owner)
  add_executable(facegraph_test_headers "${PROJECT_SOURCE_DIR}/tests/test_headers.cpp")
  facegraph_test_target_defaults(facegraph_test_headers)
  facegraph_precompile_headers(facegraph_test_headers ${FACEGRAPH_TEST_HEADERS})
endfunction()

# facegraph_add_test(NAME SOURCES src... LIBS lib... [LABELS label...] [NO_PRECOMPILED_HEADERS])
# One executable per test file; every GoogleTest case becomes a CTest test.
function(facegraph_add_test name)
  cmake_parse_arguments(ARG "NO_PRECOMPILED_HEADERS" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  facegraph_test_target_defaults(${name})
  if(FACEGRAPH_PRECOMPILED_HEADERS AND NOT ARG_NO_PRECOMPILED_HEADERS)
    target_precompile_headers(${name} REUSE_FROM facegraph_test_headers)
  endif()
  set(_labels ${ARG_LABELS})
  if(NOT _labels)
    set(_labels fast)
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
    TEST_LIST ${name}_TESTS
    DISCOVERY_TIMEOUT 60)
  # gtest_discover_tests flattens list-valued PROPERTIES (LABELS "slow;data" would become a
  # property named "data"), so the labels are set by a script CTest runs after the discovered
  # tests are defined.
  set(_label_script "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  file(GENERATE OUTPUT "${_label_script}" CONTENT
    "if(DEFINED ${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${_labels}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${_label_script}")
endfunction()

# facegraph_add_bench(NAME SOURCES src... LIBS lib...)
function(facegraph_add_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark facegraph_warnings)
  target_compile_definitions(${name} PRIVATE
    FACEGRAPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FACEGRAPH_DATA_DIR="${FACEGRAPH_DATA_DIR}")
endfunction()
