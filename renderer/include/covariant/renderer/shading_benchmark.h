#pragma once

// Timing of shading variants alone, without tracing: the cost per shaded sample that `bench`
// reports in its shading section and that the validate notes quote. No test times anything with
// it; the tests only check what it returns.

#include <covariant/renderer/instance_transforms.h>
#include <covariant/renderer/shading_variant.h>
#include <covariant/scenes/scene.h>

#include <cstdint>
#include <string>
#include <vector>

namespace covariant {

// `count` surface points spread over the scene's instances (an instance, a triangle and a point
// on it drawn uniformly; analytic spheres get a point of the unit sphere), as the renderer would
// hand them to a variant: object-space point and normals, and the world point A p_m + t.
std::vector<SurfacePoint> sampleSurfacePoints(const Scene& scene,
                                              const std::vector<InstanceTransforms>& transforms,
                                              std::size_t count, std::uint64_t seed);

struct ShadingTiming {
  std::string name;
  double medianNsPerSample = 0.0;
  double minNsPerSample = 0.0, maxNsPerSample = 0.0;  // the spread over the repetitions
  int repetitions = 0;
  std::size_t samples = 0;
};

// Shades every point with every variant (every light visible, so that no shadow test enters the
// figure), `repetitions` times, the variants interleaved within each repetition so that they
// share the machine's state; one row per variant, in order.
std::vector<ShadingTiming> timeShading(const ShadingContext& context,
                                       const std::vector<SurfacePoint>& points,
                                       const std::vector<const ShadingVariantInfo*>& variants,
                                       int repetitions);

}  // namespace covariant
