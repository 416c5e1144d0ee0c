find_package(GTest REQUIRED)
include(GoogleTest)

# covariant_add_test(name source... LIBS lib...): one GoogleTest binary, tests discovered by ctest.
function(covariant_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main covariant_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    COVARIANT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" COVARIANT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(geometry)
add_subdirectory(scenes)
add_subdirectory(renderer)
add_subdirectory(cli)
# A tiny outside project built against the installed package: covariant used as a plugin.
add_test(NAME consumer.find_package COMMAND ${CMAKE_COMMAND}
  -DCOVARIANT_BUILD=${PROJECT_BINARY_DIR} -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer-work -DSCENE=${PROJECT_SOURCE_DIR}/scenes/showcase.json
  -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(consumer.find_package PROPERTIES TIMEOUT 900)
