# tests/reliability/: bad inputs (the catalogue of docs/bad-inputs.md), crash safety of the
# outputs under SIGKILL, whole output sets (SIGTERM, concurrent runs, re-runs), cancellation
# under load, and the kept fuzz crash inputs. They run the real `facegraph` program and the test plugins of tests/graph/plugin, so they depend on both.
set(_reliability_libs facegraph_runner facegraph_samples nlohmann_json::nlohmann_json TBB::tbb)
set(reliability_bad_inputs_test_LABELS slow)
set(reliability_crash_safety_test_LABELS slow)
set(reliability_whole_results_test_LABELS slow)
set(reliability_cancellation_test_LABELS slow threads)
set(reliability_fuzz_regressions_test_LABELS fast)

add_custom_target(tests_reliability)
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
foreach(_src IN LISTS _tests)
  get_filename_component(_stem "${_src}" NAME_WE)
  set(_name "reliability_${_stem}")
  facegraph_add_test(${_name} SOURCES "${_src}" LIBS ${_reliability_libs}
                     LABELS ${${_name}_LABELS})
  target_compile_definitions(${_name} PRIVATE
    FACEGRAPH_PROGRAM="$<TARGET_FILE:facegraph>"
    FACEGRAPH_TEST_PLUGIN_DIR="${PROJECT_BINARY_DIR}/tests/graph/plugins")
  add_dependencies(${_name} facegraph)
  foreach(_plugin fg_test_good_plugin fg_test_throwing_plugin fg_test_old_abi_plugin)
    if(TARGET ${_plugin})
      add_dependencies(${_name} ${_plugin})
    endif()
  endforeach()
  add_dependencies(tests_reliability ${_name})
endforeach()
