cmake_minimum_required(VERSION 3.25)
project(covariant VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(COVARIANT_BUILD_TESTS "Build the test suite" ON)
option(COVARIANT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(COVARIANT_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; see scripts/fuzz)" OFF)

include(GNUInstallDirs)
include(cmake/CovariantWarnings.cmake)

if(COVARIANT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(COVARIANT_FUZZ)
  # Coverage feedback for libFuzzer in everything the targets link, plus the sanitizers.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(TBB REQUIRED)
find_package(embree 3.13 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(ZLIB REQUIRED)
# Debian's OpenImageIOConfig.cmake names a missing OpenCV include folder; pkg-config is clean.
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO)

# The layers, each using only those above it (docs/design.md): util, geometry, scenes, renderer,
# then cluster, report and bench beside each other; app is the command alone.
set(COVARIANT_LIBRARIES covariant_util covariant_geometry covariant_scenes covariant_renderer
  covariant_cluster covariant_report covariant_bench)
add_subdirectory(util)
add_subdirectory(geometry)
add_subdirectory(scenes)
add_subdirectory(renderer)
add_subdirectory(cluster)
add_subdirectory(report)
add_subdirectory(bench)
add_subdirectory(app)
# The umbrella target a host application links.
add_library(covariant INTERFACE)
add_library(covariant::covariant ALIAS covariant)
target_link_libraries(covariant INTERFACE ${COVARIANT_LIBRARIES})
install(TARGETS covariant EXPORT covariantTargets)
if(COVARIANT_SANITIZE)
  # Instrumented static libraries need the sanitizer runtimes wherever they are linked, in
  # applications built against the installed package too.
  foreach(library ${COVARIANT_LIBRARIES})
    target_link_options(${library} INTERFACE -fsanitize=address,undefined)
  endforeach()
endif()
if(COVARIANT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(COVARIANT_BUILD_TESTS)
  enable_testing()
endif()
add_subdirectory(python)  # before tests/: the docs' Python examples run with its module
if(COVARIANT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
# The Blender add-on's zip target and tests, after the Python module they render with.
add_subdirectory(blender)

# Installed package: find_package(covariant) gives covariant::covariant, and the public headers
# are those <covariant/covariant.h> includes.
get_property(COVARIANT_INCLUDE_ROOTS GLOBAL PROPERTY COVARIANT_INCLUDE_ROOTS)
set(COVARIANT_UMBRELLA ${PROJECT_SOURCE_DIR}/renderer/include/covariant/covariant.h)
configure_file(cmake/install_public_headers.cmake.in install_public_headers.cmake @ONLY)
install(SCRIPT ${CMAKE_CURRENT_BINARY_DIR}/install_public_headers.cmake)
include(CMakePackageConfigHelpers)
install(EXPORT covariantTargets NAMESPACE covariant:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/covariant)
configure_package_config_file(cmake/covariantConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/covariantConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/covariant)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/covariantConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/covariantConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/covariantConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/covariant)
