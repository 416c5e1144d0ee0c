covariant_add_library(covariant_renderer renderer
  src/embree_scene.cpp
  src/instance_transforms.cpp
  src/camera.cpp
  src/shading_context.cpp
  src/shading_registry.cpp
  src/shading_world.cpp
  src/shading_adjoint.cpp
  src/shading_model.cpp
  src/shading_model_euclidean.cpp
  src/shading_tangent.cpp
  src/shading_clip.cpp
  src/shading_flattened.cpp
  src/validation.cpp
  src/sample_witness.cpp
  src/validate_command.cpp
  src/difference_heat_map.cpp
  src/shading_benchmark.cpp
  src/renderer.cpp
  src/image_output.cpp
  src/scene_info.cpp
  src/output_file.cpp
  src/memory_budget.cpp
  src/run_stats.cpp
  src/culling.cpp
  src/cull_filter.cpp
  src/primary_rays.cpp
  src/render_limits.cpp
  src/versions.cpp
  src/render_settings.cpp)
set_source_files_properties(src/versions.cpp PROPERTIES COMPILE_DEFINITIONS COVARIANT_VERSION="${PROJECT_VERSION}")
target_link_libraries(covariant_renderer
  PUBLIC covariant_scenes glm::glm
  PRIVATE embree TBB::tbb PkgConfig::OpenImageIO nlohmann_json::nlohmann_json)

# The umbrella target a host application links.
add_library(covariant INTERFACE)
add_library(covariant::covariant ALIAS covariant)
target_link_libraries(covariant INTERFACE covariant_renderer covariant_scenes covariant_geometry)
install(TARGETS covariant EXPORT covariantTargets)

add_executable(covariant_cli
  app/main.cpp
  app/progress_bar.cpp
  app/interrupt.cpp
  app/command_render.cpp
  app/command_info.cpp
  app/resolution_option.cpp
  app/command_validate.cpp
  app/command_cull.cpp
  app/command_bench.cpp
  app/bench_harness.cpp
  app/bench_micro.cpp
  app/bench_macro.cpp
  app/bench_plot.cpp
  app/failure.cpp
  app/cluster.cpp
  app/tile_exchange.cpp)
set_target_properties(covariant_cli PROPERTIES OUTPUT_NAME covariant RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
find_package(benchmark REQUIRED)
target_link_libraries(covariant_cli PRIVATE covariant_renderer benchmark::benchmark CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb covariant_warnings)
install(TARGETS covariant_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Open MPI for `mpirun -n N covariant render|validate` (docs/distributed.md), in a module that
# the command loads only when mpirun started it: a plain run neither loads nor starts MPI.
set(MPI_CXX_SKIP_MPICXX ON)  # the C API only, from C++
find_package(MPI REQUIRED COMPONENTS CXX)
add_library(covariant_mpi MODULE app/mpi_transport.cpp)
target_link_libraries(covariant_mpi PRIVATE MPI::MPI_CXX covariant_warnings)
set_target_properties(covariant_mpi PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
install(TARGETS covariant_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/covariant)
file(RELATIVE_PATH covariant_mpi_from_bindir ${CMAKE_INSTALL_FULL_BINDIR}
  ${CMAKE_INSTALL_FULL_LIBDIR}/covariant/covariant_mpi.so)
add_dependencies(covariant_cli covariant_mpi)
target_link_libraries(covariant_cli PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(covariant_cli PRIVATE
  COVARIANT_VERSION="${PROJECT_VERSION}"
  COVARIANT_MPI_MODULE_NAME="covariant_mpi.so"
  COVARIANT_MPI_MODULE_FROM_BINDIR="${covariant_mpi_from_bindir}")
