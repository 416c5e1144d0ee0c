#include <covariant/geometry/normal_matrix.h>
#include <covariant/geometry/shading_math.h>
#include <covariant/renderer/shading_variant.h>
#include "bounce_sampling.h"
#include "light_loop.h"

#include <vector>

#include "mapped_normal.h"

namespace covariant {

namespace {

// eq. 11: n_w = normalize(sign(det A) cof(A) n_m). The cofactor matrix needs no division, and the
// sign keeps outward normals outward under mirrors; the rest is world shading.
class AdjointShading final : public ShadingVariant {
 public:
  explicit AdjointShading(const ShadingContext& context) : context_(context) {
    normalMatrices_.reserve(context.scene->instances.size());
    for (const Instance& instance : context.scene->instances)
      normalMatrices_.emplace_back(orientedCofactor(instance.worldFromObject.A));
  }

  glm::vec3 shade(const SurfacePoint& point, LightVisibility& visibility) const override {
    const EuclideanFrame<float> frame(normal(point), point.from - point.pWorld);
    return shadeWorldLights(context_, point, frame, visibility);
  }

  BounceSample sampleBounce(const SurfacePoint& point, const BounceRandom& u) const override {
    return euclideanBounce(context_, point, normal(point), point.from - point.pWorld, u);
  }

 private:
  Normal3f normal(const SurfacePoint& point) const {
    const Normal3f n = mapNormal(normalMatrices_[point.instance], point.nObject);
    if (!point.normalMapped()) return n;
    return worldMappedNormal(linearOf(context_.scene->instances[point.instance].worldFromObject),
                             point, n);
  }

  const ShadingContext& context_;
  std::vector<glm::mat3> normalMatrices_;  // sign(det A) cof(A), from the double-precision A
};

}  // namespace

ShadingVariantInfo adjointShading() {
  return makeShadingVariantInfo<AdjointShading>(
      "adjoint", "n_w = normalize(sign(det A) cof(A) n_m): the adjoint, no division", {10, 11, 14},
      Agreement::kAlways);
}

}  // namespace covariant
