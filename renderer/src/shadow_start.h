#pragma once

#include <covariant/renderer/instance_transforms.h>
#include <covariant/renderer/shading_variant.h>
#include <covariant/scenes/scene.h>
#include <glm/glm.hpp>
#include <vector>

namespace covariant {

// Where shadow rays from a hit start: on a triangle with vertex normals, the point of the smooth
// surface they describe (geometry/shadow_terminator.h), in world space so that the baked scene
// gets the same point; elsewhere the hit itself. `uv`: the hit's barycentrics (u, v) on the
// triangle; `facing`: -1 where two-sided shading turned the normals round, else 1.
glm::vec3 smoothShadowStart(const Scene& scene, const std::vector<InstanceTransforms>& transforms,
                            const SurfacePoint& point, const glm::vec2& uv, float facing);

}  // namespace covariant
