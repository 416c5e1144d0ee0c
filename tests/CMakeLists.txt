find_package(GTest REQUIRED)
include(GoogleTest)

# covariant_test_code(target): under the sanitizers the test code itself is compiled at -O0,
# still instrumented: a large GoogleTest file compiles about 8 times faster than at -O2 and 4 times
# faster than at -O1, and the libraries it tests keep the build's -O1.
function(covariant_test_code target)
  if(COVARIANT_SANITIZE)
    target_compile_options(${target} PRIVATE -O0)
  endif()
endfunction()

# covariant_add_test(name source... LIBS lib...): one GoogleTest binary, tests discovered by ctest.
function(covariant_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  covariant_test_code(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main covariant_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    COVARIANT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" COVARIANT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# covariant_add_cli_test(name source... [LIBS lib...]): a test binary that runs the covariant
# command (COVARIANT_CLI is its path), built after the command.
function(covariant_add_cli_test name)
  covariant_add_test(${name} ${ARGN})
  target_compile_definitions(${name} PRIVATE COVARIANT_CLI="$<TARGET_FILE:covariant_cli>")
  add_dependencies(${name} covariant_cli)
endfunction()

add_subdirectory(geometry)
add_subdirectory(scenes)
add_subdirectory(renderer)
add_subdirectory(cli)
add_subdirectory(docs)
add_subdirectory(gltf_validator)
# A tiny outside project built against the installed package: covariant used as a plugin.
add_test(NAME consumer.find_package COMMAND ${CMAKE_COMMAND}
  -DCOVARIANT_BUILD=${PROJECT_BINARY_DIR} -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer-work -DSCENE=${PROJECT_SOURCE_DIR}/scenes/examples/showcase.json
  -DREADME=${PROJECT_SOURCE_DIR}/README.md -DSOURCE=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(consumer.find_package PROPERTIES TIMEOUT 900)

# The .clang-format is the format: a source file that drifts from it fails the suite.
# scripts/install-deps installs Debian's clang-format.
find_program(COVARIANT_CLANG_FORMAT clang-format)
if(COVARIANT_CLANG_FORMAT)
  file(GLOB_RECURSE format_sources CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/util/*.h ${PROJECT_SOURCE_DIR}/util/*.cpp
    ${PROJECT_SOURCE_DIR}/geometry/*.h ${PROJECT_SOURCE_DIR}/geometry/*.cpp
    ${PROJECT_SOURCE_DIR}/scenes/*.h ${PROJECT_SOURCE_DIR}/scenes/*.cpp
    ${PROJECT_SOURCE_DIR}/renderer/*.h ${PROJECT_SOURCE_DIR}/renderer/*.cpp
    ${PROJECT_SOURCE_DIR}/cluster/*.h ${PROJECT_SOURCE_DIR}/cluster/*.cpp
    ${PROJECT_SOURCE_DIR}/report/*.h ${PROJECT_SOURCE_DIR}/report/*.cpp
    ${PROJECT_SOURCE_DIR}/bench/*.h ${PROJECT_SOURCE_DIR}/bench/*.cpp
    ${PROJECT_SOURCE_DIR}/app/*.h ${PROJECT_SOURCE_DIR}/app/*.cpp
    ${PROJECT_SOURCE_DIR}/python/*.h ${PROJECT_SOURCE_DIR}/python/*.cpp
    ${PROJECT_SOURCE_DIR}/tests/*.h ${PROJECT_SOURCE_DIR}/tests/*.cpp)
  add_test(NAME format.clang_format
    COMMAND ${COVARIANT_CLANG_FORMAT} --dry-run --Werror ${format_sources})
else()
  message(WARNING "clang-format not found: the format check is not part of this build's tests")
endif()

# The example environment in the repository is the one its script writes.
add_test(NAME scripts.environment_sky COMMAND bash -c "
  set -e; out=\$(mktemp); trap 'rm -f \$out' EXIT
  '${PROJECT_SOURCE_DIR}/scripts/environment-sky' \$out
  cmp \$out '${PROJECT_SOURCE_DIR}/scenes/examples/textures/sky.hdr'")

# scripts/demo installs only what the command's build needs: none of the suite's packages.
add_test(NAME scripts.install_deps_demo COMMAND bash -c "
  set -e; cd '${PROJECT_SOURCE_DIR}'
  grep -q 'install-deps --demo' scripts/demo
  demo=$(scripts/install-deps --demo --list); all=$(scripts/install-deps --list)
  for p in libgtest-dev libgmock-dev gnuplot-nox clang-format openimageio-tools; do
    if grep -qx $p <<< \"$demo\"; then echo \"demo installs $p\"; exit 1; fi
    grep -qx $p <<< \"$all\"; done
  for p in $demo; do grep -qx $p <<< \"$all\"; done")
