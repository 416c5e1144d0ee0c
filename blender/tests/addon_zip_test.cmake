# blender.addon_zip: the zip made by scripts/install-blender-addon --zip installs with Blender's
# Preferences > Add-ons > Install (bpy.ops.preferences.addon_install), enables, and lists the
# "covariant" engine. Run in a scratch user folder: -DSCRIPT -DBLENDER -DWORK.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/config)  # Blender ignores a BLENDER_USER_CONFIG that does not exist
execute_process(COMMAND ${SCRIPT} --zip ${WORK}/covariant_blender.zip RESULT_VARIABLE code)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "install-blender-addon --zip failed (${code})")
endif()
set(check "import addon_utils, bpy
bpy.ops.preferences.addon_install(filepath='${WORK}/covariant_blender.zip')
bpy.utils.refresh_script_paths()
addon_utils.modules_refresh()
bpy.ops.preferences.addon_enable(module='covariant_blender')
engines = {e.bl_idname: e.bl_label for e in bpy.types.RenderEngine.__subclasses__()}
assert engines.get('COVARIANT') == 'covariant', engines
print('engine listed:', engines['COVARIANT'])")
execute_process(COMMAND ${CMAKE_COMMAND} -E env BLENDER_USER_SCRIPTS=${WORK}/scripts
  BLENDER_USER_CONFIG=${WORK}/config
  ${BLENDER} -b --factory-startup --python-exit-code 1 --python-expr "${check}"
  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT code EQUAL 0 OR NOT out MATCHES "engine listed: covariant")
  message(FATAL_ERROR "the zip did not install and list the engine (${code}):\n${out}\n${err}")
endif()
