# The documentation's examples: JSON blocks loaded or parsed, sh blocks run. Editing a document
# rebuilds the binary, so that ctest discovers its blocks again.
covariant_add_cli_test(docs_test docs_test.cpp LIBS covariant_scenes nlohmann_json::nlohmann_json)
file(GLOB documentation CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/docs/*.md)
set_source_files_properties(docs_test.cpp PROPERTIES OBJECT_DEPENDS "${documentation}")
# The ```python examples run with the module's python3 and package (python/CMakeLists.txt).
get_property(python_command GLOBAL PROPERTY COVARIANT_PYTHON_COMMAND)
if(python_command)
  target_compile_definitions(docs_test PRIVATE "COVARIANT_PYTHON_COMMAND=\"${python_command}\"")
  add_dependencies(docs_test covariant_python)
endif()
