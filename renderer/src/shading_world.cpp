#include <covariant/renderer/lighting.h>
#include <covariant/renderer/shading_registry.h>

namespace covariant {

namespace {

// The reference: n_w = normalize(A^{-T} n_m), everything else in world space.
class WorldShading final : public ShadingVariant {
 public:
  explicit WorldShading(const ShadingContext& context) : context_(context) {}

  glm::vec3 shade(const SurfacePoint& point, LightVisibility& visibility) const override {
    const InstanceTransforms& m = (*context_.transforms)[point.instance];
    const PreparedMaterial& material =
        context_.materials[context_.scene->instances[point.instance].material];
    const glm::vec3 n = normalWorldFromObject(m, point.nObject);
    const glm::vec3 v = glm::normalize(context_.eye - point.pWorld);
    glm::vec3 color(0.f);
    for (std::size_t k = 0; k < context_.lights.size(); ++k) {
      const PreparedLight& light = context_.lights[k];
      if (light.type == LightType::kAmbient) {
        color += material.albedo * light.radiance;
        continue;
      }
      glm::vec3 l = light.toLight;
      float distanceSquared = 1.f;
      if (light.type == LightType::kPoint) {
        const glm::vec3 d = light.position - point.pWorld;
        distanceSquared = glm::dot(d, d);
        l = d / std::sqrt(distanceSquared);
      }
      const float cosNL = glm::dot(n, l);
      if (!(cosNL > 0.f) || !visibility.visible(k)) continue;
      const float cosNH = glm::dot(n, glm::normalize(l + v));
      color += reflectance(material, cosNL, cosNH) * incident(light, distanceSquared);
    }
    return color;
  }

 private:
  const ShadingContext& context_;
};

}  // namespace

ShadingVariantInfo worldShading() {
  return {"world", Agreement::kAlways, false,
          [](const ShadingContext& context) { return std::make_unique<WorldShading>(context); }};
}

}  // namespace covariant
