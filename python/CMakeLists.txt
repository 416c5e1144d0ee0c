# The Python module `import covariant` (docs/python.md): pybind11 bindings of the library for
# Debian's python3, and its tests.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  # The system's python3 (Debian's, whose packages provide numpy and pytest, and whose version
  # Debian's Blender embeds), not whichever python3 comes first on PATH.
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(WARNING "python3-dev or pybind11-dev not found (scripts/install-deps): no Python module")
  return()
endif()

set(package ${PROJECT_BINARY_DIR}/python/covariant)
pybind11_add_module(covariant_python MODULE
  src/module.cpp
  src/errors.cpp
  src/json_value.cpp
  src/released_call.cpp
  src/scene_arrays.cpp
  src/scene_object.cpp
  src/commands.cpp)
set_target_properties(covariant_python PROPERTIES OUTPUT_NAME _covariant
  LIBRARY_OUTPUT_DIRECTORY ${package})
target_link_libraries(covariant_python PRIVATE covariant_bench covariant_report covariant_renderer
  covariant_scenes covariant_util nlohmann_json::nlohmann_json TBB::tbb covariant_warnings)
# The package beside the compiled module, so that the build tree imports as installed.
set(package_files covariant/__init__.py covariant/__init__.pyi covariant/py.typed)
foreach(file ${package_files})
  configure_file(${file} ${PROJECT_BINARY_DIR}/python/${file} COPYONLY)
endforeach()

# Where Debian's python3 looks for the prefix's packages: /usr/lib/python3/dist-packages for
# /usr, PREFIX/lib/python3.X/dist-packages otherwise (/usr/local's is on its sys.path; any
# other prefix goes on PYTHONPATH).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(python_default lib/python3/dist-packages)
else()
  set(python_default lib/python3.${Python3_VERSION_MINOR}/dist-packages)
endif()
set(COVARIANT_PYTHON_INSTALL_DIR ${python_default} CACHE STRING
  "Where the covariant package is installed, relative to the prefix")
install(TARGETS covariant_python LIBRARY DESTINATION ${COVARIANT_PYTHON_INSTALL_DIR}/covariant)
install(FILES ${package_files} DESTINATION ${COVARIANT_PYTHON_INSTALL_DIR}/covariant)

if(NOT COVARIANT_BUILD_TESTS)
  return()
endif()
# One ctest per test file, run by Debian's pytest against the build tree's package.
set(python_environment PYTHONPATH=${PROJECT_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1
  COVARIANT_SOURCE_DIR=${PROJECT_SOURCE_DIR} COVARIANT_CLI=$<TARGET_FILE:covariant_cli>
  COVARIANT_BUILD_DIR=${PROJECT_BINARY_DIR} COVARIANT_CMAKE=${CMAKE_COMMAND})
if(COVARIANT_SANITIZE)
  # python3 itself is not instrumented: the sanitizer runtimes must be loaded first, and
  # CPython's interned objects, alive until exit, are no leaks.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
    OUTPUT_VARIABLE libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so
    OUTPUT_VARIABLE libubsan OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND python_environment "LD_PRELOAD=${libasan} ${libubsan}"
    ASAN_OPTIONS=detect_leaks=0:halt_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1)
endif()
# How tests/docs runs the documentation's ```python examples: this python3 with this package.
list(JOIN python_environment "' '" quoted)
set_property(GLOBAL PROPERTY COVARIANT_PYTHON_COMMAND "env '${quoted}' ${Python3_EXECUTABLE}")
file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
foreach(test ${python_tests})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME python.${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${python_environment}" TIMEOUT 600)
endforeach()
