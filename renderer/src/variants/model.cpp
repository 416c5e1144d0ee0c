#include <covariant/geometry/normal_map.h>
#include <covariant/geometry/shading_math.h>
#include <covariant/renderer/light_loop.h>
#include <covariant/renderer/shading_variant.h>

#include <vector>

namespace covariant {

namespace {

// Shading in modeling space with the Riemannian metric G = A^T A: the lights and the eye are
// moved into modeling space with A^{-1} once per render, the surface point is p_m, and every
// length (normal, light, view, half vector, point-light distance) is measured with G or G^{-1},
// which makes the result the world result (eq. 16-19).
class ModelShading final : public ShadingVariant {
 public:
  explicit ModelShading(const ShadingContext& context)
      : context_(context), lightCount_(context.lights.size()) {
    const std::vector<Instance>& instances = context.scene->instances;
    perInstance_.resize(instances.size());
    lights_.resize(instances.size() * lightCount_);
    for (std::size_t i = 0; i < instances.size(); ++i) {
      const Affine& worldFromObject = instances[i].worldFromObject;
      const glm::dmat3 objectFromWorld = glm::inverse(worldFromObject.A);
      const glm::dmat3 metric = firstFundamentalMatrix(worldFromObject.A);
      PerInstance& m = perInstance_[i];
      m.metric = glm::mat3(metric);
      m.inverseMetric = glm::mat3(inverseFirstFundamentalMatrix(objectFromWorld));
      m.volume = float(std::abs(glm::determinant(worldFromObject.A)));
      m.eye = glm::vec3(
          objectFromWorldPoint(objectFromWorld, worldFromObject.t, glm::dvec3(context.eye)));
      for (std::size_t k = 0; k < lightCount_; ++k) {
        const PreparedLight& light = context.lights[k];
        glm::dvec3 l(0.0);
        if (light.type == LightType::kDirectional) {
          // The unit vector towards the light, unit in G: A^{-1} l_w / |A^{-1} l_w|_G.
          l = objectFromWorld * glm::dvec3(light.toLight);
          l /= std::sqrt(metricLengthSquared(metric, l));
        } else if (light.type == LightType::kPoint) {
          l = objectFromWorldPoint(objectFromWorld, worldFromObject.t, glm::dvec3(light.position));
        }
        lights_[i * lightCount_ + k] = glm::vec3(l);
      }
    }
  }

  glm::vec3 shade(const SurfacePoint& point, LightVisibility& visibility) const override {
    const PerInstance& m = perInstance_[point.instance];
    const glm::vec3* lights = &lights_[point.instance * lightCount_];
    // A normal map's frame in modeling space: lengths by G, the cross product pulled back.
    const glm::vec3 n =
        point.normalMapped()
            ? perturbedNormalCovector(m.metric, m.inverseMetric, m.volume, point.nObject,
                                      glm::vec3(point.tObject), point.tObject.w, point.mapNormal)
            : point.nObject;
    const RiemannianFrame<float> frame(m.metric, m.inverseMetric, n, m.eye - point.pObject);
    return shadeLights(context_, point, frame, visibility,
                       [&](std::size_t k, glm::vec3& l, float& distanceSquared) {
                         if (context_.lights[k].type != LightType::kPoint) {
                           l = lights[k];
                           distanceSquared = 1.f;
                           return;
                         }
                         const glm::vec3 d = lights[k] - point.pObject;
                         distanceSquared = frame.lengthSquared(d);  // d_m^T G d_m = |d_w|^2
                         l = d / std::sqrt(distanceSquared);
                       });
  }

 private:
  struct PerInstance {
    glm::mat3 metric;         // G = A^T A
    glm::mat3 inverseMetric;  // G^{-1} = A^{-1} A^{-T}
    glm::vec3 eye;            // A^{-1}(eye - t)
    float volume;             // |det A| = sqrt(det G): the metric's cross product
  };
  const ShadingContext& context_;
  std::size_t lightCount_;
  std::vector<PerInstance> perInstance_;
  // Per instance, per light: directional, the unit (in G) vector towards it; point, its position
  // A^{-1}(p - t); ambient, unused.
  std::vector<glm::vec3> lights_;
};

}  // namespace

ShadingVariantInfo modelShading() {
  return makeShadingVariantInfo<ModelShading>(
      "model",
      "lights and view moved into modeling space with A^{-1}; norms from the metric G = A^T A",
      {15, 16, 17, 18, 19}, Agreement::kAlways);
}

}  // namespace covariant
