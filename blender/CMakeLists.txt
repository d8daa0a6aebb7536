# blender/: the add-on. `blender_addon_zip` writes BUILD/blender/facegraph_blender.zip, installable
# with Edit > Preferences > Add-ons > Install: the add-on's Python files, the sample presets, and
# the facegraph package with the compiled module (python/) inside it.
set(_addon_src "${CMAKE_CURRENT_SOURCE_DIR}/facegraph_blender")
set(_stage "${CMAKE_CURRENT_BINARY_DIR}/stage")
set(_addon "${_stage}/facegraph_blender")
set(_zip "${CMAKE_CURRENT_BINARY_DIR}/facegraph_blender.zip")
file(GLOB _addon_files CONFIGURE_DEPENDS "${_addon_src}/*.py")
set(_presets "${PROJECT_SOURCE_DIR}/samples/supplemental_retarget.json"
             "${PROJECT_SOURCE_DIR}/samples/mocap_retarget.json"
             "${PROJECT_SOURCE_DIR}/samples/base_retarget.json")
file(GLOB _package_files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/python/facegraph/*.py")

add_custom_command(OUTPUT "${_zip}"
  COMMAND "${CMAKE_COMMAND}" -E rm -rf "${_stage}"
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${_addon}/presets" "${_addon}/facegraph"
  COMMAND "${CMAKE_COMMAND}" -E copy ${_addon_files} "${_addon}/"
  COMMAND "${CMAKE_COMMAND}" -E copy ${_presets} "${_addon}/presets/"
  COMMAND "${CMAKE_COMMAND}" -E copy ${_package_files} "$<TARGET_FILE:_facegraph>"
          "$<TARGET_FILE:facegraph_graph>" "${_addon}/facegraph/"
  COMMAND "${CMAKE_COMMAND}" -E rm -f "${_zip}"
  COMMAND "${CMAKE_COMMAND}" -E chdir "${_stage}"
          "${CMAKE_COMMAND}" -E tar cf "${_zip}" --format=zip facegraph_blender
  DEPENDS ${_addon_files} ${_presets} ${_package_files} _facegraph facegraph_graph
  COMMENT "Writing the Blender add-on ${_zip}"
  VERBATIM)
add_custom_target(blender_addon_zip ALL DEPENDS "${_zip}")
