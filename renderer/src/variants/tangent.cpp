#include <covariant/geometry/normal.h>
#include <covariant/geometry/shading_math.h>
#include <covariant/renderer/shading_variant.h>
#include "bounce_sampling.h"
#include "light_loop.h"

#include "mapped_normal.h"

namespace covariant {

namespace {

// The classic bug: the normal transformed like a tangent (a difference of points), n_w =
// normalize(A n_m). Right for similarities, where A and A^{-T} differ by a positive scale;
// wrong under non-uniform scale and shear (fig. 1 of the derivation).
class TangentShading final : public ShadingVariant {
 public:
  explicit TangentShading(const ShadingContext& context) : context_(context) {}

  glm::vec3 shade(const SurfacePoint& point, LightVisibility& visibility) const override {
    const EuclideanFrame<float> frame(normal(point), point.from - point.pWorld);
    return shadeWorldLights(context_, point, frame, visibility);
  }

  // Its paths go on around its own (wrong) normal too.
  BounceSample sampleBounce(const SurfacePoint& point, const BounceRandom& u) const override {
    return euclideanBounce(context_, point, normal(point), point.from - point.pWorld, u);
  }

 private:
  Normal3f normal(const SurfacePoint& point) const {
    const glm::mat3 A = linearOf(context_.scene->instances[point.instance].worldFromObject);
    const Normal3f n = mapLikeTangent(A, point.nObject);  // the wrong map, on purpose
    return point.normalMapped() ? worldMappedNormal(A, point, n) : n;
  }

  const ShadingContext& context_;
};

}  // namespace

ShadingVariantInfo tangentShading() {
  return makeShadingVariantInfo<TangentShading>(
      "tangent", "n_w = normalize(A n_m): the normal treated like a tangent, the classic bug",
      {6, 13}, Agreement::kSimilarityOnly);
}

}  // namespace covariant
