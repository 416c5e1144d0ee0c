# Distributed rendering (docs/distributed.md): the cluster of ranks mpirun started, the tile
# exchange between them and the failures they agree on. Open MPI itself is in a module that the
# library loads only when mpirun started the process: a plain run neither loads nor starts MPI.
covariant_add_library(covariant_cluster cluster
  src/cluster.cpp
  src/tile_exchange.cpp
  src/failure.cpp)
target_link_libraries(covariant_cluster PUBLIC covariant_renderer PRIVATE TBB::tbb ${CMAKE_DL_LIBS})

set(MPI_CXX_SKIP_MPICXX ON)  # the C API only, from C++
find_package(MPI REQUIRED COMPONENTS CXX)
add_library(covariant_mpi MODULE mpi/mpi_transport.cpp)
target_include_directories(covariant_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(covariant_mpi PRIVATE MPI::MPI_CXX covariant_warnings)
set_target_properties(covariant_mpi PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
install(TARGETS covariant_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/covariant)
file(RELATIVE_PATH covariant_mpi_from_bindir ${CMAKE_INSTALL_FULL_BINDIR}
  ${CMAKE_INSTALL_FULL_LIBDIR}/covariant/covariant_mpi.so)
target_compile_definitions(covariant_cluster PRIVATE
  COVARIANT_MPI_MODULE_NAME="covariant_mpi.so"
  COVARIANT_MPI_MODULE_FROM_BINDIR="${covariant_mpi_from_bindir}")
