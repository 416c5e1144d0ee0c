# The sections of `covariant bench` and their measurement machinery (Google Benchmark for the
# micro-benchmarks, repeated runs for seconds-long figures), gnuplot's plot of the scaling rows
# and the Embree XML scene that Embree's own viewer is timed on.
find_package(benchmark REQUIRED)
covariant_add_library(covariant_bench bench
  src/harness.cpp
  src/micro.cpp
  src/macro.cpp
  src/plot.cpp
  src/embree_xml.cpp
  src/viewer.cpp
  src/child_process.cpp
  src/gltf_grid.cpp
  src/cycles.cpp
  src/cycles_blender.cpp
  src/run.cpp)
target_link_libraries(covariant_bench
  PUBLIC covariant_renderer benchmark::benchmark nlohmann_json::nlohmann_json
  PRIVATE covariant_report TBB::tbb PkgConfig::OpenImageIO)
# The micro-benchmarks time renderer internals (surface points, the smooth shadow start, bare
# primary rays): the renderer's own headers, in the build tree only.
target_include_directories(covariant_bench PRIVATE ${PROJECT_SOURCE_DIR}/renderer/src)
# blender/cycles_import.py, the import the Cycles comparisons share, as the string
# kCyclesImportPy: the bench writes it into the script it gives Blender.
set(cycles_import ${PROJECT_SOURCE_DIR}/blender/cycles_import.py)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${cycles_import})
file(READ ${cycles_import} COVARIANT_CYCLES_IMPORT_PY)
configure_file(src/cycles_import_py.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cycles_import_py.h
  @ONLY)
target_include_directories(covariant_bench PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
