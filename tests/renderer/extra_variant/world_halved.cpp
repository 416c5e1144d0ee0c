// A variant as a newcomer adds one: this file, and one line in variants/variants.h. The test
// build (tests/renderer/CMakeLists.txt) compiles it with the registry and the built-in list plus
// that line. Half of world's light: expected to differ from world, and it does.
#include <covariant/geometry/shading_math.h>
#include <covariant/renderer/shading_variant.h>
#include "bounce_sampling.h"
#include "light_loop.h"

namespace covariant {

namespace {

class WorldHalved final : public ShadingVariant {
 public:
  explicit WorldHalved(const ShadingContext& context) : context_(context) {}

  glm::vec3 shade(const SurfacePoint& point, LightVisibility& visibility) const override {
    const EuclideanFrame<float> frame(normal(point), point.from - point.pWorld);
    return 0.5f * shadeWorldLights(context_, point, frame, visibility);
  }

  // Paths go on as world's, drawn around the same normal (bounce_sampling.h).
  BounceSample sampleBounce(const SurfacePoint& point, const BounceRandom& u) const override {
    return euclideanBounce(context_, point, normal(point), point.from - point.pWorld, u);
  }

 private:
  Normal3f normal(const SurfacePoint& point) const {
    return mapNormalWithInverse((*context_.transforms)[point.instance].objectFromWorld,
                                point.nObject);
  }

  const ShadingContext& context_;
};

}  // namespace

ShadingVariantInfo worldHalvedShading() {
  return makeShadingVariantInfo<WorldHalved>("world-halved", "world at half the light", {9, 14},
                                             Agreement::kSimilarityOnly);
}

}  // namespace covariant
