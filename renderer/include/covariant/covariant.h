#pragma once

// covariant's public API in one header: load a scene (JSON scene file or glTF), render it with
// any shading variant, validate the variants against each other, classify back faces, describe
// the scene. The installed package holds exactly the headers this one includes, directly or not.

#include <covariant/geometry/affine.h>
#include <covariant/geometry/backface.h>
#include <covariant/geometry/normal_matrix.h>
#include <covariant/geometry/plane.h>
#include <covariant/geometry/shapes.h>
#include <covariant/geometry/transform_class.h>
#include <covariant/geometry/triangle_mesh.h>
#include <covariant/renderer/camera.h>
#include <covariant/renderer/cull_filter.h>
#include <covariant/renderer/culling.h>
#include <covariant/renderer/image.h>
#include <covariant/renderer/image_output.h>
#include <covariant/renderer/memory_budget.h>
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/scene_info.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/renderer/validation.h>
#include <covariant/scenes/gltf_loader.h>
#include <covariant/scenes/instance_grid.h>
#include <covariant/scenes/obj_reader.h>
#include <covariant/scenes/scene.h>
#include <covariant/scenes/scene_entries.h>
#include <covariant/scenes/scene_file.h>
#include <covariant/scenes/scene_loader.h>
#include <covariant/util/input_error.h>
