# tests/ mirrors the source folders. Every <folder>/<name>_test.cpp is its own executable
# <folder>_<name>_test linked against that folder's library (a nested folder's "/" is a "_":
# core/io/obj_test.cpp is core_io_obj_test). A test file that needs labels other than "fast" sets
# <folder>_<name>_test_LABELS in the folder's labels.cmake. tests_<folder> builds a folder's tests,
# those of its nested folders included (tests_core also builds tests_core_io).
# Helpers more than one folder (or bench/) uses live in tests/support/, included as
# "tests/support/NAME.hpp".

facegraph_add_test_headers_owner()

function(facegraph_add_test_folder folder)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  string(REPLACE "/" "_" _id "${folder}")
  file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp")
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/labels.cmake")
    include("${CMAKE_CURRENT_SOURCE_DIR}/${folder}/labels.cmake")
  endif()
  add_custom_target(tests_${_id})
  foreach(_src IN LISTS _tests)
    get_filename_component(_stem "${_src}" NAME_WE)
    set(_name "${_id}_${_stem}")
    facegraph_add_test(${_name} SOURCES "${_src}" LIBS ${ARG_LIBS} LABELS ${${_name}_LABELS})
    add_dependencies(tests_${_id} ${_name})
  endforeach()
  # A nested folder is added after its parent.
  get_filename_component(_parent "${folder}" DIRECTORY)
  if(_parent)
    string(REPLACE "/" "_" _parent_id "${_parent}")
    add_dependencies(tests_${_parent_id} tests_${_id})
  endif()
endfunction()

# The algorithms' tests read their fixtures through core/io.
facegraph_add_test_folder(core LIBS facegraph_core facegraph_io TBB::tbb nlohmann_json::nlohmann_json)
facegraph_add_test_folder(core/io LIBS facegraph_io TBB::tbb nlohmann_json::nlohmann_json)
if(TARGET facegraph_graph)
  facegraph_add_test_folder(graph LIBS facegraph_graph nlohmann_json::nlohmann_json)
  add_subdirectory(graph/plugin)
endif()
if(TARGET facegraph_samples)
  facegraph_add_test_folder(samples LIBS facegraph_samples nlohmann_json::nlohmann_json)
endif()
if(TARGET facegraph_nodes)
  facegraph_add_test_folder(nodes LIBS facegraph_nodes facegraph_samples nlohmann_json::nlohmann_json)
endif()
if(TARGET facegraph_runner)
  facegraph_add_test_folder(cli LIBS facegraph_runner facegraph_samples nlohmann_json::nlohmann_json)
endif()
# Folders whose tests need more than a test folder's defaults (Qt, Python, Blender, ...) declare
# them in their own CMakeLists.txt.
foreach(_folder ui python blender reliability)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${_folder}/CMakeLists.txt")
    add_subdirectory(${_folder})
  endif()
endforeach()
