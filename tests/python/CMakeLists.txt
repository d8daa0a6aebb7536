# The facegraph Python module under Debian's python3 (the interpreter Blender 3.4 embeds).
if(TARGET _facegraph)
  add_test(NAME python_module_test
           COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/module_test.py"
                   --facegraph "$<TARGET_FILE:facegraph>")
  set_tests_properties(python_module_test PROPERTIES
    LABELS "python"
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    TIMEOUT 300)
endif()
