# Real Blender, headless, on the procedural sample: the add-on (installed from its zip) and the
# import of the exported glTF and FBX rigs. Without blender on PATH the tests report why and are
# skipped.
# Sanitizer builds leave them out: they check facegraph's own code, which the cli and nodes tests
# run on the same sample; here Blender's runtime would dominate.
if(FACEGRAPH_SANITIZE)
  return()
endif()
find_program(FACEGRAPH_BLENDER blender)
set(_frames 12)  # few frames keep each Blender run to seconds; the sample still adds shapes

find_program(FACEGRAPH_XVFB_RUN xvfb-run)

# facegraph_add_blender_test(NAME SCRIPT [WINDOW] -- script arguments): background Blender, or
# with WINDOW a Blender with a window on a virtual X display (xvfb-run).
function(facegraph_add_blender_test name script)
  cmake_parse_arguments(ARG "WINDOW" "" "" ${ARGN})
  set(_script "${CMAKE_CURRENT_SOURCE_DIR}/${script}")
  if(NOT FACEGRAPH_BLENDER)
    set(_command "${CMAKE_COMMAND}" -E echo "SKIP ${name}: blender is not installed (apt-get install blender)")
  elseif(ARG_WINDOW AND NOT FACEGRAPH_XVFB_RUN)
    set(_command "${CMAKE_COMMAND}" -E echo "SKIP ${name}: xvfb-run is not installed (apt-get install xvfb xauth)")
  elseif(ARG_WINDOW)
    set(_command "${FACEGRAPH_XVFB_RUN}" -a "${FACEGRAPH_BLENDER}" --factory-startup
                 --python "${_script}" -- ${ARG_UNPARSED_ARGUMENTS})
  else()
    set(_command "${FACEGRAPH_BLENDER}" -b --factory-startup --python-exit-code 1
                 --python "${_script}" -- ${ARG_UNPARSED_ARGUMENTS})
  endif()
  add_test(NAME ${name} COMMAND ${_command})
  # The add-on is installed into a scratch user folder, never the user's Blender config.
  set(_user "${CMAKE_CURRENT_BINARY_DIR}/${name}_user")
  set_tests_properties(${name} PROPERTIES
    LABELS "blender;slow"
    TIMEOUT 600
    SKIP_REGULAR_EXPRESSION "^SKIP "
    ENVIRONMENT "BLENDER_USER_SCRIPTS=${_user}/scripts;BLENDER_USER_CONFIG=${_user}/config")
endfunction()

if(TARGET blender_addon_zip)
  facegraph_add_blender_test(blender_addon_test addon_test.py
    --facegraph "$<TARGET_FILE:facegraph>"
    --zip "${PROJECT_BINARY_DIR}/blender/facegraph_blender.zip" --frames ${_frames})
  # The modal Run in a real window: progress, result, one undo step.
  facegraph_add_blender_test(blender_modal_test modal_test.py WINDOW
    --facegraph "$<TARGET_FILE:facegraph>"
    --zip "${PROJECT_BINARY_DIR}/blender/facegraph_blender.zip" --frames ${_frames})
endif()
if(TARGET facegraph)
  facegraph_add_blender_test(blender_rig_import_test rig_import_test.py
    --facegraph "$<TARGET_FILE:facegraph>" --frames ${_frames})
endif()
