#include <covariant/geometry/shading_math.h>
#include <covariant/renderer/shading_variant.h>
#include "bounce_sampling.h"
#include "light_loop.h"

#include "mapped_normal.h"

namespace covariant {

namespace {

// The reference: n_w = normalize(A^{-T} n_m), everything else in world space; normal maps
// perturb n_w in world space with the tangent A T_m.
class WorldShading final : public ShadingVariant {
 public:
  explicit WorldShading(const ShadingContext& context) : context_(context) {}

  glm::vec3 shade(const SurfacePoint& point, LightVisibility& visibility) const override {
    const EuclideanFrame<float> frame(referenceNormal(context_, point), point.from - point.pWorld);
    return shadeWorldLights(context_, point, frame, visibility);
  }

  BounceSample sampleBounce(const SurfacePoint& point, const BounceRandom& u) const override {
    return euclideanBounce(context_, point, referenceNormal(context_, point),
                           point.from - point.pWorld, u);
  }

 private:
  const ShadingContext& context_;
};

}  // namespace

ShadingVariantInfo worldShading() {
  return makeShadingVariantInfo<WorldShading>(
      "world", "n_w = normalize(A^{-T} n_m), shading in world space: the reference", {9, 14, 20},
      Agreement::kAlways);
}

}  // namespace covariant
