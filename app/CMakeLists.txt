# The `covariant` command. Its code is a static library too, so that tests can call the commands
# directly; neither is part of the installed package.
add_library(covariant_app STATIC
  progress_bar.cpp
  interrupt.cpp
  render_limits.cpp
  run_stats.cpp
  validate_command.cpp
  file_sha256.cpp
  report_images.cpp
  validation_page.cpp
  command_render.cpp
  command_info.cpp
  info_report.cpp
  resolution_option.cpp
  command_validate.cpp
  command_cull.cpp
  command_bench.cpp
  bench_harness.cpp
  bench_micro.cpp
  bench_macro.cpp
  bench_plot.cpp
  embree_xml.cpp
  bench_viewer.cpp
  failure.cpp
  usage_error.cpp
  common_options.cpp
  report_output.cpp
  cluster.cpp
  tile_exchange.cpp)
target_include_directories(covariant_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(benchmark REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of the scene in validate's reports
target_link_libraries(covariant_app
  PUBLIC covariant_renderer CLI11::CLI11
  PRIVATE benchmark::benchmark nlohmann_json::nlohmann_json TBB::tbb OpenSSL::Crypto
  covariant_warnings)

add_executable(covariant_cli main.cpp)
set_target_properties(covariant_cli PROPERTIES OUTPUT_NAME covariant RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(covariant_cli PRIVATE covariant_app covariant_warnings)
target_compile_definitions(covariant_cli PRIVATE COVARIANT_VERSION="${PROJECT_VERSION}")
install(TARGETS covariant_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Open MPI for `mpirun -n N covariant render|validate` (docs/distributed.md), in a module that
# the command loads only when mpirun started it: a plain run neither loads nor starts MPI.
set(MPI_CXX_SKIP_MPICXX ON)  # the C API only, from C++
find_package(MPI REQUIRED COMPONENTS CXX)
add_library(covariant_mpi MODULE mpi_transport.cpp)
target_link_libraries(covariant_mpi PRIVATE MPI::MPI_CXX covariant_warnings)
set_target_properties(covariant_mpi PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
install(TARGETS covariant_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/covariant)
file(RELATIVE_PATH covariant_mpi_from_bindir ${CMAKE_INSTALL_FULL_BINDIR}
  ${CMAKE_INSTALL_FULL_LIBDIR}/covariant/covariant_mpi.so)
add_dependencies(covariant_cli covariant_mpi)
target_link_libraries(covariant_app PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(covariant_app PRIVATE
  COVARIANT_MPI_MODULE_NAME="covariant_mpi.so"
  COVARIANT_MPI_MODULE_FROM_BINDIR="${covariant_mpi_from_bindir}")
