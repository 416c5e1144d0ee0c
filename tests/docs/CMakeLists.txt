# The documentation's examples: JSON blocks loaded or parsed, sh blocks run. Editing a document
# rebuilds the binary, so that ctest discovers its blocks again.
covariant_add_cli_test(docs_test docs_test.cpp LIBS covariant_scenes nlohmann_json::nlohmann_json)
file(GLOB documentation CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/docs/*.md)
set_source_files_properties(docs_test.cpp PROPERTIES OBJECT_DEPENDS "${documentation}")
