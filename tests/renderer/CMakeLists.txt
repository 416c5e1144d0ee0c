covariant_add_test(renderer_test
  embree_scene_test.cpp
  instance_paths_test.cpp
  camera_test.cpp
  sampler_test.cpp
  normal_aov_test.cpp
  flattened_equivalence_test.cpp
  determinism_test.cpp
  image_output_test.cpp
  output_file_test.cpp
  memory_budget_test.cpp
  culling_test.cpp
  shading_variants_test.cpp
  ellipsoid_normal_test.cpp
  vertex_color_test.cpp
  texture_test.cpp
  normal_map_test.cpp
  alpha_test.cpp
  validation_test.cpp
  validation_failure_test.cpp
  hit_records_test.cpp
  surface_points_test.cpp
  render_settings_test.cpp
  shadow_terminator_test.cpp
  bench_harness_test.cpp
  progress_line_test.cpp
  image_reduce_test.cpp
  report_images_test.cpp
  embree_xml_test.cpp
  gltf_grid_test.cpp
  pbr_test.cpp
  adaptive_sampling_test.cpp
  area_light_test.cpp
  environment_light_test.cpp
  path_validation_test.cpp
  path_sensitivity_test.cpp
  path_tracer_test.cpp
  LIBS covariant_renderer covariant_report covariant_bench covariant_app)
# White-box tests see the renderer's own headers (renderer/src) too.
target_include_directories(renderer_test PRIVATE ${PROJECT_SOURCE_DIR}/renderer/src)

# "A variant is one file and one line", tried: the registry compiled again beside a copy of the
# built-in list with one more line, and the new variant's file; the rest is the renderer library.
set(extra_variant_dir ${CMAKE_CURRENT_BINARY_DIR}/extra_variant)
configure_file(${PROJECT_SOURCE_DIR}/renderer/src/shading_registry.cpp
  ${extra_variant_dir}/shading_registry.cpp COPYONLY)
file(READ ${PROJECT_SOURCE_DIR}/renderer/src/variants/variants.h built_in_variants)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/renderer/src/variants/variants.h)
file(CONFIGURE OUTPUT ${extra_variant_dir}/variants/variants.h
  CONTENT "${built_in_variants}COVARIANT_SHADING_VARIANT(worldHalvedShading)\n" @ONLY)
covariant_add_test(extra_variant_test
  extra_variant/extra_variant_test.cpp
  extra_variant/world_halved.cpp
  ${extra_variant_dir}/shading_registry.cpp
  LIBS covariant_renderer)
target_include_directories(extra_variant_test PRIVATE ${PROJECT_SOURCE_DIR}/renderer/src)

# The family of ill-conditioned scenes `validate` must judge right (its own binary: it renders
# ~60 scenes with every variant; fewer pixels under the sanitizers).
covariant_add_test(validation_family_test validation_family_test.cpp LIBS covariant_renderer)
if(COVARIANT_SANITIZE)
  target_compile_definitions(validation_family_test PRIVATE COVARIANT_SANITIZE=1)
endif()
