# The Blender add-on (docs/blender.md): `cmake --build B --target blender_addon_zip` writes
# B/covariant_blender.zip; its tests run Debian's blender headless against the build tree's
# covariant Python module, in a scratch user folder (the user's Blender is not touched).
set(addon_zip ${PROJECT_BINARY_DIR}/covariant_blender.zip)
add_custom_target(blender_addon_zip
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/install-blender-addon --zip ${addon_zip}
  COMMENT "Writing ${addon_zip}")

if(NOT COVARIANT_BUILD_TESTS)
  return()
endif()
set(blender_tests blender.install_addon blender.addon_zip blender.conversion
  blender.normals_match_cycles blender.light_units blender.pbr_matches_cycles
  blender.gi_matches_cycles)
find_program(COVARIANT_BLENDER blender)
if(NOT COVARIANT_BLENDER OR NOT TARGET covariant_python OR COVARIANT_SANITIZE)
  if(NOT COVARIANT_BLENDER)
    set(reason "blender not found (scripts/install-deps installs Debian's blender)")
  elseif(NOT TARGET covariant_python)
    set(reason "the covariant Python module is not built (python3-dev, pybind11-dev)")
  else()
    # The sanitizers' runtimes must come first in the process: Blender is not built with them.
    set(reason "a sanitized module does not load into Debian's uninstrumented blender")
  endif()
  foreach(test ${blender_tests})
    add_test(NAME ${test} COMMAND ${CMAKE_COMMAND} -E echo "skipped: ${reason}")
    set_tests_properties(${test} PROPERTIES SKIP_REGULAR_EXPRESSION "skipped: ")
  endforeach()
  return()
endif()

set(work ${CMAKE_CURRENT_BINARY_DIR}/test-work)
set(blender_environment BLENDER_USER_SCRIPTS=${work}/user/scripts
  BLENDER_USER_CONFIG=${work}/user/config PYTHONPATH=${PROJECT_BINARY_DIR}/python
  PYTHONDONTWRITEBYTECODE=1)
# The install script puts the add-on into the (scratch) user add-on folder and enables it.
add_test(NAME blender.install_addon COMMAND ${CMAKE_COMMAND} -E env ${blender_environment}
  ${PROJECT_SOURCE_DIR}/scripts/install-blender-addon --blender ${COVARIANT_BLENDER})
set_tests_properties(blender.install_addon PROPERTIES FIXTURES_SETUP blender_addon TIMEOUT 120)
# The zip installs through Blender's own add-on installer and lists the engine.
add_test(NAME blender.addon_zip COMMAND ${CMAKE_COMMAND}
  -DSCRIPT=${PROJECT_SOURCE_DIR}/scripts/install-blender-addon -DBLENDER=${COVARIANT_BLENDER}
  -DWORK=${work}/zip -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/addon_zip_test.cmake)
set_tests_properties(blender.addon_zip PROPERTIES TIMEOUT 120)
# What the add-on makes of the camera, multi-material and flat instances, spot and area lights.
add_test(NAME blender.conversion COMMAND ${CMAKE_COMMAND} -E env ${blender_environment}
  ${COVARIANT_BLENDER} -b --factory-startup --python-exit-code 1 --addons covariant_blender
  --python ${CMAKE_CURRENT_SOURCE_DIR}/tests/conversion.py)
set_tests_properties(blender.conversion PROPERTIES FIXTURES_REQUIRED blender_addon TIMEOUT 120)
# The test scene through the add-on and through Cycles: passes compared (tests/compare.py).
add_test(NAME blender.normals_match_cycles COMMAND ${CMAKE_COMMAND} -E env ${blender_environment}
  ${COVARIANT_BLENDER} -b --factory-startup --python-exit-code 1 --addons covariant_blender
  --python ${CMAKE_CURRENT_SOURCE_DIR}/tests/compare.py -- --out ${work}/compare
  --validate-report ${work}/compare/validate.html)
set_tests_properties(blender.normals_match_cycles PROPERTIES FIXTURES_REQUIRED blender_addon
  TIMEOUT 300 DEPENDS covariant_python)
# A point light and a sun on a Lambertian plane: covariant's Combined equals Cycles' direct light;
# then a base colour image on it.
add_test(NAME blender.light_units COMMAND ${CMAKE_COMMAND} -E env ${blender_environment}
  ${COVARIANT_BLENDER} -b --factory-startup --python-exit-code 1 --addons covariant_blender
  --python ${CMAKE_CURRENT_SOURCE_DIR}/tests/light_units.py -- --out ${work}/light-units)
set_tests_properties(blender.light_units PROPERTIES FIXTURES_REQUIRED blender_addon TIMEOUT 300)
# glTF's metallic-roughness spheres and alpha, sidedness and mirrored panels, rendered by the
# module and by Cycles through Blender's glTF importer, compared per region
# (tests/pbr_compare.py, docs/pbr-vs-cycles.md).
add_test(NAME blender.pbr_matches_cycles COMMAND ${CMAKE_COMMAND} -E env ${blender_environment}
  ${COVARIANT_BLENDER} -b --factory-startup --python-exit-code 1
  --python ${CMAKE_CURRENT_SOURCE_DIR}/tests/pbr_compare.py -- --out ${work}/pbr)
set_tests_properties(blender.pbr_matches_cycles PROPERTIES TIMEOUT 300 DEPENDS covariant_python)
# The path tracer against Cycles' on a Lambertian box where light bounces: direct, path-traced and
# bounced light per region (tests/gi_compare.py, docs/gi-vs-cycles.md).
add_test(NAME blender.gi_matches_cycles COMMAND ${CMAKE_COMMAND} -E env ${blender_environment}
  ${COVARIANT_BLENDER} -b --factory-startup --python-exit-code 1
  --python ${CMAKE_CURRENT_SOURCE_DIR}/tests/gi_compare.py -- --out ${work}/gi --scale 0.5)
set_tests_properties(blender.gi_matches_cycles PROPERTIES TIMEOUT 300 DEPENDS covariant_python)
