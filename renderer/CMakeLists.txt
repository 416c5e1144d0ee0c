# A shading variant is one file in src/variants/ and one line in src/variants/variants.h.
file(GLOB shading_variants CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/variants/*.cpp)
covariant_add_library(covariant_renderer renderer
  ${shading_variants}
  src/embree_scene.cpp
  src/instance_transforms.cpp
  src/camera.cpp
  src/shading_context.cpp
  src/environment_light.cpp
  src/shading_registry.cpp
  src/validation.cpp
  src/difference_locations.cpp
  src/hit_records.cpp
  src/difference_heat_map.cpp
  src/image_reduce.cpp
  src/spread.cpp
  src/surface_points.cpp
  src/renderer.cpp
  src/sobol_sampler.cpp
  src/aov.cpp
  src/render_stats.cpp
  src/sample_offset.cpp
  src/surface_hit.cpp
  src/tile_tracer.cpp
  src/adaptive_sampling.cpp
  src/round_trace.cpp
  src/uv_footprint.cpp
  src/image_output.cpp
  src/tone_mapping.cpp
  src/aov_pictures.cpp
  src/shadow_start.cpp
  src/area_lights.cpp
  src/light_sampler.cpp
  src/bounce_sampling.cpp
  src/path_tracer.cpp
  src/path_forks.cpp
  src/scene_info.cpp
  src/memory_budget.cpp
  src/culling.cpp
  src/cull_filter.cpp
  src/coverage_filter.cpp
  src/primary_rays.cpp
  src/versions.cpp
  src/render_settings.cpp
  src/render_limits.cpp)
# The headers in src/ are the renderer's own: a variant's light loop, the tile tracer's helpers.
target_include_directories(covariant_renderer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_source_files_properties(src/versions.cpp PROPERTIES COMPILE_DEFINITIONS COVARIANT_VERSION="${PROJECT_VERSION}")
target_link_libraries(covariant_renderer
  PUBLIC covariant_scenes glm::glm
  PRIVATE embree TBB::tbb PkgConfig::OpenImageIO nlohmann_json::nlohmann_json)

