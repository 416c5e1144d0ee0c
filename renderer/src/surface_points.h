#pragma once

// Surface points for timing shading variants alone, without tracing: what `bench` shades in its
// shading section.

#include <covariant/renderer/instance_transforms.h>
#include <covariant/renderer/shading_variant.h>
#include <covariant/scenes/scene.h>

#include <cstdint>
#include <vector>

namespace covariant {

// `count` surface points spread over the scene's instances (an instance, a triangle and a point
// on it drawn uniformly; analytic spheres get a point of the unit sphere), as the renderer would
// hand them to a variant: object-space point and normals, and the world point A p_m + t.
std::vector<SurfacePoint> sampleSurfacePoints(const Scene& scene,
                                              const std::vector<InstanceTransforms>& transforms,
                                              std::size_t count, std::uint64_t seed);

}  // namespace covariant
