covariant_add_test(geometry_test
  affine_test.cpp
  normal_matrix_test.cpp
  normal_test.cpp
  transform_class_test.cpp
  shapes_test.cpp
  backface_test.cpp
  shading_math_test.cpp
  shadow_terminator_test.cpp
  brdf_test.cpp
  piecewise_constant_test.cpp
  brdf_sampling_test.cpp
  equirectangular_test.cpp
  hemisphere_test.cpp
  sampling_frame_test.cpp
  LIBS covariant_geometry)

# `A * n` for a normal is a compile error (normal.h): GCC says "no match for 'operator*'", Clang
# "invalid operands to binary expression".
add_test(NAME geometry.normal_times_matrix_does_not_compile COMMAND ${CMAKE_COMMAND}
  -DCOMPILER=${CMAKE_CXX_COMPILER} -DINCLUDE=${PROJECT_SOURCE_DIR}/geometry/include
  -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/compile_errors/normal_times_matrix.cpp
  -DDEFINE=COVARIANT_MAP_LIKE_A_VECTOR "-DEXPECTED=operator\\*|invalid operands"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_error.cmake)
