# Editor tests: one executable per *_test.cpp, all sharing ui_test_main.cpp (a QApplication
# around GoogleTest; listing the tests needs no display, so discovery works anywhere).
# Offscreen tests (label ui) run with QT_QPA_PLATFORM=offscreen and a recovery folder of their
# own; editor_e2e_test.cpp runs as one CTest test under Xvfb (labels ui;slow).
if(NOT TARGET facegraph_ui)
  return()
endif()

file(GLOB _ui_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
set(_ui_libs facegraph_ui Qt6::Test nlohmann_json::nlohmann_json)
add_custom_target(tests_ui)
foreach(_src IN LISTS _ui_tests)
  get_filename_component(_stem "${_src}" NAME_WE)
  set(_name "ui_${_stem}")
  if(_stem MATCHES "^views_" AND NOT TARGET facegraph_ui_views)
    continue()  # the inspector's own tests, built with it
  endif()
  if(_stem STREQUAL "editor_e2e_test")
    add_executable(${_name} "${_src}" "${CMAKE_CURRENT_SOURCE_DIR}/ui_test_main.cpp")
    target_link_libraries(${_name} PRIVATE ${_ui_libs} GTest::gtest GTest::gmock facegraph_warnings)
    target_compile_definitions(${_name} PRIVATE
      FACEGRAPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      FACEGRAPH_BINARY_DIR="${PROJECT_BINARY_DIR}"
      FACEGRAPH_DATA_DIR="${FACEGRAPH_DATA_DIR}")
    add_test(NAME ${_name}
      COMMAND xvfb-run -a -s "-screen 0 1280x1024x24" "$<TARGET_FILE:${_name}>"
      WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
    if(TARGET facegraph)
      add_dependencies(${_name} facegraph)  # it writes the sample with the real program
    endif()
    set_tests_properties(${_name} PROPERTIES LABELS "ui;slow" TIMEOUT 600
      ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1;FACEGRAPH_EDITOR_RECOVERY_DIR=${CMAKE_CURRENT_BINARY_DIR}/recovery-e2e")
  else()
    # ui_test_main.cpp defines main(), so gtest_main's archive member is never linked.
    facegraph_add_test(${_name} SOURCES "${_src}" "${CMAKE_CURRENT_SOURCE_DIR}/ui_test_main.cpp"
                       LIBS ${_ui_libs} LABELS ui NO_PRECOMPILED_HEADERS)
    set(_env_script "${CMAKE_CURRENT_BINARY_DIR}/${_name}_environment.cmake")
    file(GENERATE OUTPUT "${_env_script}" CONTENT
      "if(DEFINED ${_name}_TESTS)\n  set_tests_properties(\${${_name}_TESTS} PROPERTIES ENVIRONMENT \"QT_QPA_PLATFORM=offscreen\")\nendif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${_env_script}")
    if(_stem MATCHES "^views_" AND TARGET facegraph)
      add_dependencies(${_name} facegraph)  # the plots tests write the sample with the program
    endif()
  endif()
  add_dependencies(tests_ui ${_name})
endforeach()
