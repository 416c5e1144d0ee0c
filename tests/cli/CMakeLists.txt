covariant_add_test(cli_test cli_test.cpp LIBS covariant_renderer nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE COVARIANT_CLI="$<TARGET_FILE:covariant_cli>")
add_dependencies(cli_test covariant_cli)
