#pragma once

// `render --cull SPACE`: primary rays ignore back-facing hits, decided by that space's test of
// backface.h inside the Embree intersection filter (not Embree's compile-time culling).

#include <covariant/geometry/backface.h>
#include <covariant/renderer/embree_scene.h>
#include <covariant/renderer/instance_transforms.h>
#include <covariant/scenes/scene.h>

#include <functional>
#include <vector>

namespace covariant {

using PrimaryFilterFactory = std::function<HitFilter(
    const Scene& traced, const std::vector<InstanceTransforms>& transforms)>;

// For RenderSettings::primaryFilter. Each render computes every instance's setup once, from the
// traced scene's camera eye; each candidate hit then tests the plane of its prototype triangle
// (modeling-space winding, outward). Hits on analytic spheres always count. On the flattened
// scene the baked winding is already outward (flipped for mirrors), so the same test holds.
PrimaryFilterFactory backFaceCullingFilter(CullSpace space);

}  // namespace covariant
