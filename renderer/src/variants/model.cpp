#include <covariant/geometry/light_sampling.h>
#include <covariant/geometry/normal_map.h>
#include <covariant/geometry/punctual_light.h>
#include <covariant/geometry/sampling_frame.h>
#include <covariant/geometry/shading_math.h>
#include <covariant/renderer/shading_variant.h>
#include "light_loop.h"
#include "mapped_normal.h"
#include "space_bounce.h"

#include <algorithm>
#include <vector>

namespace covariant {

template <>
struct FrameVector<RiemannianFrame<double>> {
  using type = glm::dvec3;
};

namespace {

// Shading in modeling space with the Riemannian metric G = A^T A: the lights and the eye are
// moved into modeling space with A^{-1} once per render, the surface point is p_m, and every
// length (normal, light, view, half vector, point-light distance) is measured with G or G^{-1},
// which makes the result the world result (eq. 16-19). The metric is held as its factor R
// (G = R^T R, from A): |v|_G = |R v|, |n|_{G^-1} = |R^{-T} n|, which keeps the error at
// eps cond(A) where G itself gave eps cond(A)^2; and in double, because any float object-space
// vector carries eps cond(A) of world error (docs/design.md, "Shading spaces"). A spot light's
// axis is the covector A^T a_w, whose dot product with the unit l_m is the world cosine of the
// cone.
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
      PerInstance& m = perInstance_[i];
      m.objectFromWorld = glm::inverse(worldFromObject.A);
      m.translation = worldFromObject.t;
      m.factor = metricFactor(worldFromObject.A);
      m.inverseFactorT = glm::transpose(glm::inverse(m.factor));
      m.volume = std::abs(glm::determinant(worldFromObject.A));
      m.eye = objectFromWorldPoint(m.objectFromWorld, m.translation, glm::dvec3(context.eye));
      for (std::size_t k = 0; k < lightCount_; ++k) {
        const PreparedLight& light = context.lights[k];
        glm::dvec3& l = lights_[i * lightCount_ + k];
        if (light.type == LightType::kDirectional) {
          l = directionInModel(m, glm::dvec3(light.toLight));
        } else if (isPositional(light.type)) {
          l = objectFromWorldPoint(m.objectFromWorld, m.translation, glm::dvec3(light.position));
        }
        // The spot axis as a covector, A^T a_w: unit in G^{-1}, and its plain dot product with a
        // modeling-space vector is the world one (eq. 15).
        if (spots)
          spotAxes_[i * lightCount_ + k] =
              glm::transpose(worldFromObject.A) * glm::dvec3(light.spotAxis);
      }
    }
  }

  glm::vec3 shade(const SurfacePoint& point, LightVisibility& visibility) const override {
    const PerInstance& m = perInstance_[point.instance];
    const std::size_t first = point.instance * lightCount_;
    // p_m = A^{-1}(p_w - t) again, in double: the float point.pObject carries eps cond(A) of
    // world error, as would any float object-space vector (docs/design.md).
    const glm::dvec3 p =
        objectFromWorldPoint(m.objectFromWorld, m.translation, glm::dvec3(point.pWorld));
    const RiemannianFrame<double> frame(m.factor, m.inverseFactorT, normal(m, point),
                                        toFrom(m, point, p));
    return shadeLights(
        context_, point, frame, visibility,
        [&](std::size_t k, glm::dvec3& l, float& falloff) {
          toLight(frame, p, first + k, context_.lights[k], l, falloff);
        },
        [&](const glm::vec3& w, glm::dvec3& l) { l = directionInModel(m, glm::dvec3(w)); },
        [&](const EmitterSample& sample, glm::dvec3& l, float& lightPdf) {
          toEmitter(frame, p, m, point.instance, sample, l, lightPdf);
        });
  }

  // Drawn in modeling space (docs/design.md, "Every bounce in every space"): the world sampling
  // frame built with the metric (eq. 35), the view's local coordinates from G inner products,
  // the local direction laid out in that frame and its cosines through the metric; A maps the
  // direction to world only for the ray.
  BounceSample sampleBounce(const SurfacePoint& point, const BounceRandom& u) const override {
    const PerInstance& m = perInstance_[point.instance];
    const glm::dvec3 p =
        objectFromWorldPoint(m.objectFromWorld, m.translation, glm::dvec3(point.pWorld));
    const Normal3d nu = normal(m, point);
    const glm::dvec3 v = toFrom(m, point, p);
    const RiemannianFrame<double> frame(m.factor, m.inverseFactorT, nu, v);
    const SamplingFrame<glm::dvec3> axes =
        metricSamplingFrame(m.inverseFactorT, m.objectFromWorld, nu);
    const glm::dvec3 vLocal =
        toMetricSamplingFrame(m.factor, axes, v / std::sqrt(frame.lengthSquared(v)));
    const glm::dmat3& A = context_.scene->instances[point.instance].worldFromObject.A;
    return bounceInSpace(context_, point, frame, vLocal, axes.seam, u,
                         [&](const glm::dvec3& local, glm::dvec3& l, glm::dvec3& world) {
                           const glm::dvec3 d = fromSamplingFrame(axes, local);
                           l = d / std::sqrt(frame.lengthSquared(d));  // unit in G
                           world = glm::normalize(A * d);
                         });
  }

 private:
  struct PerInstance;

  // The view vector in modeling space, towards the eye or a path's previous vertex.
  static glm::dvec3 toFrom(const PerInstance& m, const SurfacePoint& point, const glm::dvec3& p) {
    if (point.depth == 0) return m.eye - p;
    return objectFromWorldPoint(m.objectFromWorld, m.translation, glm::dvec3(point.from)) - p;
  }

  // The shading normal covector: n_m, or with a normal map the perturbed covector A^T n'_w,
  // computed through the metric (normal_map.h).
  static Normal3d normal(const PerInstance& m, const SurfacePoint& point) {
    if (!point.normalMapped()) return Normal3d(point.nObject);
    return perturbedNormalCovector(m.factor, m.inverseFactorT, m.volume, Normal3d(point.nObject),
                                   glm::dvec3(glm::vec3(point.tObject)), double(point.tObject.w),
                                   point.mapNormal);
  }

  // A world direction as the unit vector in G towards it: A^{-1} l_w / |A^{-1} l_w|_G.
  static glm::dvec3 directionInModel(const PerInstance& m, const glm::dvec3& lWorld) {
    const glm::dvec3 l = m.objectFromWorld * lWorld;
    return l / glm::length(m.factor * l);
  }

  // The unit (in G) vector towards the light and its falloff, every length through the metric.
  void toLight(const RiemannianFrame<double>& frame, const glm::dvec3& p, std::size_t slot,
               const PreparedLight& light, glm::dvec3& l, float& falloff) const {
    if (light.type == LightType::kDirectional) {  // ambient lights never get here
      l = lights_[slot];
      falloff = 1.f;
      return;
    }
    const glm::dvec3 d = lights_[slot] - p;
    const double distanceSquared = frame.lengthSquared(d);  // d_m^T G d_m = |d_w|^2
    l = d / std::sqrt(distanceSquared);
    falloff = inverseSquareFalloff(static_cast<float>(distanceSquared));
    if (light.type == LightType::kSpot)  // cos(axis, -l): covector A^T a_w on the unit l_m
      falloff *= spotAttenuation(static_cast<float>(-glm::dot(spotAxes_[slot], l)), light.coneScale,
                                 light.coneOffset);
  }

  // The unit (in G) vector towards an emitter sample and the light technique's solid-angle
  // density, its distance through the metric and its cosine at the emitter as the covector
  // A^T n_w of the emitter's normal on the unit l_m (eq. 15); a light at infinity as a
  // directional light.
  void toEmitter(const RiemannianFrame<double>& frame, const glm::dvec3& p, const PerInstance& m,
                 std::uint32_t instance, const EmitterSample& sample, glm::dvec3& l,
                 float& lightPdf) const {
    if (sample.atInfinity) {  // the density is the light's
      l = directionInModel(m, sample.position);
      lightPdf = sample.lightPdf;
      return;
    }
    const glm::dvec3 d =
        objectFromWorldPoint(m.objectFromWorld, m.translation, sample.position) - p;
    const double distanceSquared = frame.lengthSquared(d);
    l = d / std::sqrt(distanceSquared);
    const glm::dmat3& A = context_.scene->instances[instance].worldFromObject.A;
    const double cosEmitter = glm::dot(glm::transpose(A) * glm::dvec3(sample.normal), l);
    lightPdf =
        static_cast<float>(solidAnglePdf(double(sample.lightPdf), distanceSquared, cosEmitter));
  }

  // Double precision: float storage of any of these costs eps cond(A) (docs/design.md).
  struct PerInstance {
    glm::dmat3 factor;           // R, G = A^T A = R^T R
    glm::dmat3 inverseFactorT;   // R^{-T}, G^{-1} = R^{-1} R^{-T}
    glm::dmat3 objectFromWorld;  // A^{-1}
    glm::dvec3 translation;      // t
    glm::dvec3 eye;              // A^{-1}(eye - t)
    double volume;               // |det A| = sqrt(det G): the metric's cross product
  };
  const ShadingContext& context_;
  std::size_t lightCount_;
  std::vector<PerInstance> perInstance_;
  // Per instance, per light: directional, the unit (in G) vector towards it; point and spot, its
  // position A^{-1}(p - t); ambient, unused.
  std::vector<glm::dvec3> lights_;
  // Per instance, per light: A^T a_w; empty in a scene without spot lights.
  std::vector<glm::dvec3> spotAxes_;
};

}  // namespace

ShadingVariantInfo modelShading() {
  return makeShadingVariantInfo<ModelShading>(
      "model",
      "lights and view moved into modeling space with A^{-1}; norms from the metric G = A^T A = "
      "R^T R",
      {15, 16, 17, 18, 19, 34, 35}, Agreement::kAlways);
}

}  // namespace covariant
