# The Khronos glTF-Validator (npm package gltf-validator, pinned by package-lock.json) as the
# oracle of the glTF importer. Its setup step installs it with `scripts/install-deps
# --gltf-validator` (npm ci; a no-op when the pinned version is installed).
find_program(COVARIANT_NODE node)
if(NOT COVARIANT_NODE)
  message(WARNING "node not found: the glTF-Validator oracle test is not part of this build")
  return()
endif()
add_test(NAME gltf_validator.install COMMAND ${PROJECT_SOURCE_DIR}/scripts/install-deps --gltf-validator)
set_tests_properties(gltf_validator.install PROPERTIES FIXTURES_SETUP gltf_validator TIMEOUT 300)

add_executable(gltf_validator_test gltf_validator_test.cpp)
covariant_test_code(gltf_validator_test)
target_link_libraries(gltf_validator_test PRIVATE covariant_scenes nlohmann_json::nlohmann_json
  GTest::gtest_main covariant_warnings)
target_include_directories(gltf_validator_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(gltf_validator_test PRIVATE
  COVARIANT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" COVARIANT_NODE="${COVARIANT_NODE}")
gtest_discover_tests(gltf_validator_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED gltf_validator)
