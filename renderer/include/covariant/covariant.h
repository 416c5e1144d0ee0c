#pragma once

// covariant's public API in one header: load a scene (JSON scene file or glTF), render it with
// any shading variant, validate the variants against each other and write the report page,
// classify back faces, describe the scene, render across the ranks mpirun started, benchmark.
// The installed package holds exactly the headers this one includes, directly or not; the
// layers are util, geometry, scenes, renderer, then cluster, report and bench (docs/design.md).

#include <covariant/util/available_memory.h>
#include <covariant/util/file_source.h>
#include <covariant/util/format_bytes.h>
#include <covariant/util/input_error.h>
#include <covariant/util/input_file.h>
#include <covariant/util/nearest_name.h>
#include <covariant/util/output_file.h>
#include <covariant/util/report_output.h>

#include <covariant/geometry/affine.h>
#include <covariant/geometry/backface.h>
#include <covariant/geometry/brdf.h>
#include <covariant/geometry/brdf_sampling.h>
#include <covariant/geometry/equirectangular.h>
#include <covariant/geometry/hemisphere.h>
#include <covariant/geometry/light_sampling.h>
#include <covariant/geometry/luminance.h>
#include <covariant/geometry/normal.h>
#include <covariant/geometry/normal_map.h>
#include <covariant/geometry/normal_matrix.h>
#include <covariant/geometry/piecewise_constant.h>
#include <covariant/geometry/plane.h>
#include <covariant/geometry/punctual_light.h>
#include <covariant/geometry/shading_math.h>
#include <covariant/geometry/shadow_terminator.h>
#include <covariant/geometry/shapes.h>
#include <covariant/geometry/transform_class.h>
#include <covariant/geometry/triangle_mesh.h>

#include <covariant/scenes/default_lighting.h>
#include <covariant/scenes/gltf_loader.h>
#include <covariant/scenes/instance_grid.h>
#include <covariant/scenes/obj_reader.h>
#include <covariant/scenes/scene.h>
#include <covariant/scenes/scene_entries.h>
#include <covariant/scenes/scene_file.h>
#include <covariant/scenes/scene_loader.h>

#include <covariant/renderer/aov.h>
#include <covariant/renderer/aov_pictures.h>
#include <covariant/renderer/camera.h>
#include <covariant/renderer/cull_filter.h>
#include <covariant/renderer/culling.h>
#include <covariant/renderer/difference_heat_map.h>
#include <covariant/renderer/environment_light.h>
#include <covariant/renderer/image.h>
#include <covariant/renderer/image_output.h>
#include <covariant/renderer/image_reduce.h>
#include <covariant/renderer/limits.h>
#include <covariant/renderer/memory_budget.h>
#include <covariant/renderer/rank_stats.h>
#include <covariant/renderer/render_cancelled.h>
#include <covariant/renderer/render_limits.h>
#include <covariant/renderer/render_settings.h>
#include <covariant/renderer/render_stats.h>
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/sample_offset.h>
#include <covariant/renderer/scene_info.h>
#include <covariant/renderer/setting_error.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/renderer/sobol_sampler.h>
#include <covariant/renderer/spread.h>
#include <covariant/renderer/validation.h>
#include <covariant/renderer/versions.h>

#include <covariant/cluster/cluster.h>
#include <covariant/cluster/failure.h>
#include <covariant/cluster/tile_exchange.h>
#include <covariant/cluster/transport.h>

#include <covariant/report/info_report.h>
#include <covariant/report/render_run.h>
#include <covariant/report/report_images.h>
#include <covariant/report/run_stats.h>
#include <covariant/report/validate_run.h>
#include <covariant/report/validation_page.h>

#include <covariant/bench/embree_xml.h>
#include <covariant/bench/gltf_grid.h>
#include <covariant/bench/harness.h>
#include <covariant/bench/plot.h>
#include <covariant/bench/run.h>
#include <covariant/bench/sections.h>
