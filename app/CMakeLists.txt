# The `covariant` command: parsing, printing, exit codes, the progress bar and the SIGINT flag.
# Its code is a static library too, so that tests can call the commands directly; neither is
# part of the installed package.
add_library(covariant_app STATIC
  progress_bar.cpp
  interrupt.cpp
  command_render.cpp
  command_info.cpp
  resolution_option.cpp
  command_validate.cpp
  command_cull.cpp
  command_bench.cpp
  usage_error.cpp
  common_options.cpp)
target_include_directories(covariant_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(covariant_app
  PUBLIC covariant_cluster covariant_report covariant_bench CLI11::CLI11
  PRIVATE nlohmann_json::nlohmann_json TBB::tbb covariant_warnings)

add_executable(covariant_cli main.cpp)
set_target_properties(covariant_cli PROPERTIES OUTPUT_NAME covariant RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(covariant_cli PRIVATE covariant_app covariant_warnings)
target_compile_definitions(covariant_cli PRIVATE COVARIANT_VERSION="${PROJECT_VERSION}")
install(TARGETS covariant_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# `mpirun -n N covariant` loads the MPI module (cluster/) from beside the command.
add_dependencies(covariant_cli covariant_mpi)
