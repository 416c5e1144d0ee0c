#include <covariant/geometry/punctual_light.h>
#include <covariant/geometry/shading_math.h>
#include <covariant/renderer/light_loop.h>
#include <covariant/renderer/shading_variant.h>

#include <algorithm>
#include <vector>

namespace covariant {

namespace {

// Shading in modeling space with the Riemannian metric G = A^T A: the lights and the eye are
// moved into modeling space with A^{-1} once per render, the surface point is p_m, and every
// length (normal, light, view, half vector, point-light distance) is measured with G or G^{-1},
// which makes the result the world result (eq. 16-19); a spot light's axis is the covector
// A^T a_w, whose dot product with the unit l_m is the world cosine of the cone.
class ModelShading final : public ShadingVariant {
 public:
  explicit ModelShading(const ShadingContext& context)
      : context_(context), lightCount_(context.lights.size()) {
    const std::vector<Instance>& instances = context.scene->instances;
    perInstance_.resize(instances.size());
    lights_.resize(instances.size() * lightCount_);
    const bool spots =
        std::any_of(context.lights.begin(), context.lights.end(),
                    [](const PreparedLight& l) { return l.type == LightType::kSpot; });
    spotAxes_.resize(spots ? instances.size() * lightCount_ : 0);
    for (std::size_t i = 0; i < instances.size(); ++i) {
      const Affine& worldFromObject = instances[i].worldFromObject;
      const glm::dmat3 objectFromWorld = glm::inverse(worldFromObject.A);
      const glm::dmat3 metric = firstFundamentalMatrix(worldFromObject.A);
      PerInstance& m = perInstance_[i];
      m.metric = glm::mat3(metric);
      m.inverseMetric = glm::mat3(inverseFirstFundamentalMatrix(objectFromWorld));
      m.eye = glm::vec3(
          objectFromWorldPoint(objectFromWorld, worldFromObject.t, glm::dvec3(context.eye)));
      for (std::size_t k = 0; k < lightCount_; ++k) {
        const PreparedLight& light = context.lights[k];
        glm::dvec3 l(0.0);
        if (light.type == LightType::kDirectional) {
          // The unit vector towards the light, unit in G: A^{-1} l_w / |A^{-1} l_w|_G.
          l = objectFromWorld * glm::dvec3(light.toLight);
          l /= std::sqrt(metricLengthSquared(metric, l));
        } else if (isPositional(light.type)) {
          l = objectFromWorldPoint(objectFromWorld, worldFromObject.t, glm::dvec3(light.position));
        }
        lights_[i * lightCount_ + k] = glm::vec3(l);
        // The spot axis as a covector, A^T a_w: unit in G^{-1}, and its plain dot product with a
        // modeling-space vector is the world one (eq. 15).
        if (spots)
          spotAxes_[i * lightCount_ + k] =
              glm::vec3(glm::transpose(worldFromObject.A) * glm::dvec3(light.spotAxis));
      }
    }
  }

  glm::vec3 shade(const SurfacePoint& point, LightVisibility& visibility) const override {
    const PerInstance& m = perInstance_[point.instance];
    const std::size_t first = point.instance * lightCount_;
    const RiemannianFrame<float> frame(m.metric, m.inverseMetric, point.nObject,
                                       m.eye - point.pObject);
    return shadeLights(context_, point, frame, visibility,
                       [&](std::size_t k, glm::vec3& l, float& falloff) {
                         toLight(frame, point, first + k, context_.lights[k], l, falloff);
                       });
  }

 private:
  // The unit (in G) vector towards the light and its falloff, every length through the metric.
  void toLight(const RiemannianFrame<float>& frame, const SurfacePoint& point, std::size_t slot,
               const PreparedLight& light, glm::vec3& l, float& falloff) const {
    if (light.type == LightType::kDirectional) {  // ambient lights never get here
      l = lights_[slot];
      falloff = 1.f;
      return;
    }
    const glm::vec3 d = lights_[slot] - point.pObject;
    const float distanceSquared = frame.lengthSquared(d);  // d_m^T G d_m = |d_w|^2
    l = d / std::sqrt(distanceSquared);
    falloff = inverseSquareFalloff(distanceSquared);
    if (light.type == LightType::kSpot)  // cos(axis, -l): covector A^T a_w on the unit l_m
      falloff *= spotAttenuation(-glm::dot(spotAxes_[slot], l), light.coneScale, light.coneOffset);
  }

  struct PerInstance {
    glm::mat3 metric;         // G = A^T A
    glm::mat3 inverseMetric;  // G^{-1} = A^{-1} A^{-T}
    glm::vec3 eye;            // A^{-1}(eye - t)
  };
  const ShadingContext& context_;
  std::size_t lightCount_;
  std::vector<PerInstance> perInstance_;
  // Per instance, per light: directional, the unit (in G) vector towards it; point and spot, its
  // position A^{-1}(p - t); ambient, unused.
  std::vector<glm::vec3> lights_;
  // Per instance, per light: A^T a_w; empty in a scene without spot lights.
  std::vector<glm::vec3> spotAxes_;
};

}  // namespace

ShadingVariantInfo modelShading() {
  return makeShadingVariantInfo<ModelShading>(
      "model",
      "lights and view moved into modeling space with A^{-1}; norms from the metric G = A^T A",
      {15, 16, 17, 18, 19}, Agreement::kAlways);
}

}  // namespace covariant
