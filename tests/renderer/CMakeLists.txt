covariant_add_test(renderer_test
  embree_scene_test.cpp
  instance_paths_test.cpp
  camera_test.cpp
  normal_aov_test.cpp
  flattened_equivalence_test.cpp
  determinism_test.cpp
  image_output_test.cpp
  output_file_test.cpp
  memory_budget_test.cpp
  culling_test.cpp
  shading_math_test.cpp
  shading_variants_test.cpp
  ellipsoid_normal_test.cpp
  validation_test.cpp
  shading_benchmark_test.cpp
  render_settings_test.cpp
  LIBS covariant_renderer covariant_app)
