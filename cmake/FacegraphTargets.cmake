# Project-wide compile settings and helpers for declaring libraries, tests and benchmarks.

add_library(facegraph_warnings INTERFACE)
target_compile_options(facegraph_warnings INTERFACE -Wall -Wextra -Wpedantic)

if(FACEGRAPH_SANITIZE)
  string(REPLACE ";" "," _fg_sanitizers "${FACEGRAPH_SANITIZE}")
  add_compile_options(-fsanitize=${_fg_sanitizers} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_fg_sanitizers})
endif()

# facegraph_add_test(NAME SOURCES src... LIBS lib... [LABELS label...])
# One executable per test file; every GoogleTest case becomes a CTest test.
function(facegraph_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main
                        facegraph_warnings)
  target_compile_definitions(${name} PRIVATE
    FACEGRAPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FACEGRAPH_BINARY_DIR="${PROJECT_BINARY_DIR}"
    FACEGRAPH_DATA_DIR="${FACEGRAPH_DATA_DIR}")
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
