covariant_add_test(renderer_test
  embree_scene_test.cpp
  camera_test.cpp
  normal_aov_test.cpp
  flattened_equivalence_test.cpp
  determinism_test.cpp
  image_output_test.cpp
  LIBS covariant_renderer)
