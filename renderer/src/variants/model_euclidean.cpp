#include <covariant/geometry/normal_map.h>
#include <covariant/geometry/punctual_light.h>
#include <covariant/geometry/sampling_frame.h>
#include <covariant/geometry/shading_math.h>
#include <covariant/renderer/shading_variant.h>
#include "bounce_sampling.h"
#include "light_loop.h"

#include <vector>

namespace covariant {

namespace {

// Modeling-space shading that forgets the metric: lights and eye moved in with A^{-1} as in
// `model`, but normal, light, view and half vector normalised with the plain Euclidean norm of
// modeling space (eq. 15 applied to vectors that are not unit in world space). The cosines are
// right exactly when G = s^2 I (a similarity), where every vector's length is off by the same s.
// The point-light falloff and the spot cone are world ones: a Euclidean modeling-space distance
// would be off by s under any similarity too, and the error this variant exists to show is the
// cosine's.
class ModelEuclideanShading final : public ShadingVariant {
 public:
  explicit ModelEuclideanShading(const ShadingContext& context)
      : context_(context), lightCount_(context.lights.size()) {
    const std::vector<Instance>& instances = context.scene->instances;
    eyes_.resize(instances.size());
    axes_.resize(instances.size());
    lights_.resize(instances.size() * lightCount_);
    for (std::size_t i = 0; i < instances.size(); ++i) {
      const Affine& worldFromObject = instances[i].worldFromObject;
      const glm::dmat3 objectFromWorld = glm::inverse(worldFromObject.A);
      // The world axes moved in and normalised with the Euclidean norm (eq. 35 without the
      // metric): the world frame for a similarity, a skewed one otherwise.
      const glm::dmat3 axes = objectFromWorld * samplingAxes<double>();
      for (int c = 0; c < 3; ++c) axes_[i][c] = glm::vec3(glm::normalize(axes[c]));
      eyes_[i] = glm::vec3(
          objectFromWorldPoint(objectFromWorld, worldFromObject.t, glm::dvec3(context.eye)));
      for (std::size_t k = 0; k < lightCount_; ++k) {
        const PreparedLight& light = context.lights[k];
        glm::dvec3 l(0.0);
        if (light.type == LightType::kDirectional)
          l = glm::normalize(objectFromWorld * glm::dvec3(light.toLight));
        else if (isPositional(light.type))
          l = objectFromWorldPoint(objectFromWorld, worldFromObject.t, glm::dvec3(light.position));
        lights_[i * lightCount_ + k] = glm::vec3(l);
      }
    }
  }

  glm::vec3 shade(const SurfacePoint& point, LightVisibility& visibility) const override {
    const glm::vec3* lights = &lights_[point.instance * lightCount_];
    const EuclideanFrame<float> frame(normal(point), toFrom(point));
    return shadeLights(
        context_, point, frame, visibility,
        [&](std::size_t k, glm::vec3& l, float& falloff) {
          const PreparedLight& light = context_.lights[k];
          if (light.type == LightType::kDirectional) {  // ambient lights never get here
            l = lights[k];
            falloff = 1.f;
            return;
          }
          l = glm::normalize(lights[k] - point.pObject);
          // The falloff and the cone as `world` has them.
          const glm::vec3 d = light.position - point.pWorld;
          const float distanceSquared = glm::dot(d, d);
          falloff = inverseSquareFalloff(distanceSquared);
          if (light.type == LightType::kSpot)
            falloff *= spotAttenuation(-glm::dot(d, light.spotAxis) / std::sqrt(distanceSquared),
                                       light.coneScale, light.coneOffset);
        },
        [&](const glm::vec3& w, glm::vec3& l) {  // moved in, normalised in modeling space
          l = glm::normalize((*context_.transforms)[point.instance].objectFromWorld * w);
        },
        [&](const EmitterSample& sample, glm::vec3& l, float& lightPdf) {
          // The direction normalised in modeling space, the density as `world` has it.
          worldEmitterDirection(sample, point.pWorld, l, lightPdf);
          const InstanceTransforms& m = (*context_.transforms)[point.instance];
          l = glm::normalize(sample.atInfinity
                                 ? m.objectFromWorld * glm::vec3(sample.position)
                                 : objectFromWorldPoint(m.objectFromWorld, m.translation,
                                                        glm::vec3(sample.position)) -
                                       point.pObject);
        });
  }

  // Drawn around the modeling-space normal with Euclidean norms there, then moved out by A: the
  // direction and its weight are off exactly where the cosines are.
  BounceSample sampleBounce(const SurfacePoint& point, const BounceRandom& u) const override {
    BounceSample b =
        euclideanBounce(context_, point, normal(point), toFrom(point), u, axes_[point.instance]);
    if (b.present)
      b.direction =
          glm::normalize(context_.scene->instances[point.instance].worldFromObject.A * b.direction);
    return b;
  }

 private:
  // A normal map perturbs the object-space normal with the mesh's own tangent frame, Euclidean.
  static Normal3f normal(const SurfacePoint& point) {
    return point.normalMapped() ? perturbedNormal(point.nObject, glm::vec3(point.tObject),
                                                  point.tObject.w, point.mapNormal)
                                : point.nObject;
  }

  // The view vector in modeling space: towards the eye, or the previous vertex of a path.
  glm::vec3 toFrom(const SurfacePoint& point) const {
    if (point.depth == 0) return eyes_[point.instance] - point.pObject;
    const InstanceTransforms& m = (*context_.transforms)[point.instance];
    return objectFromWorldPoint(m.objectFromWorld, m.translation, point.from) - point.pObject;
  }

  const ShadingContext& context_;
  std::size_t lightCount_;
  std::vector<glm::vec3> eyes_;  // per instance, A^{-1}(eye - t)
  std::vector<glm::mat3> axes_;  // per instance, the sampling frame's axes A^{-1} f_i, unit
  // Per instance, per light: directional, A^{-1} l_w normalised in modeling space; point and
  // spot, A^{-1}(p - t); ambient, unused.
  std::vector<glm::vec3> lights_;
};

}  // namespace

ShadingVariantInfo modelEuclideanShading() {
  return makeShadingVariantInfo<ModelEuclideanShading>(
      "model-euclidean",
      "as model, but with Euclidean norms in modeling space: the metric forgotten", {15},
      Agreement::kSimilarityOnly);
}

}  // namespace covariant
