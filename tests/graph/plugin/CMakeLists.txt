# Test plugins for graph_plugin_test, built into one folder the test points
# FACEGRAPH_PLUGIN_PATH at, plus a file that is not a library at all.
set(FACEGRAPH_TEST_PLUGIN_DIR "${PROJECT_BINARY_DIR}/tests/graph/plugins")
set(_plugins good_plugin throwing_plugin duplicate_plugin no_entry_plugin old_abi_plugin)
foreach(_plugin IN LISTS _plugins)
  add_library(fg_test_${_plugin} MODULE ${_plugin}.cpp)
  target_link_libraries(fg_test_${_plugin} PRIVATE facegraph_graph facegraph_warnings)
  set_target_properties(fg_test_${_plugin} PROPERTIES
    PREFIX "" OUTPUT_NAME ${_plugin}
    LIBRARY_OUTPUT_DIRECTORY "${FACEGRAPH_TEST_PLUGIN_DIR}")
  if(TARGET graph_plugin_test)
    add_dependencies(graph_plugin_test fg_test_${_plugin})
  endif()
endforeach()
file(WRITE "${FACEGRAPH_TEST_PLUGIN_DIR}/garbage_plugin.so" "this is not an ELF file\n")
