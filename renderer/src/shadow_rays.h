#pragma once

// The lights' visibility from a surface point, as the shading variants ask for it.

#include <covariant/renderer/embree_scene.h>
#include <covariant/renderer/shading_variant.h>
#include "light_sampler.h"
#include "shadow_start.h"

#include "sample_hash.h"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

namespace covariant {

// How far a ray from a surface point at p starts off the surface: relative to the largest world
// coordinate, so that it outgrows the rounding of the hit point.
inline float shadowRayEpsilon(const glm::vec3& p) {
  const glm::vec3 a = glm::abs(p);
  return 1e-4f * std::max(1.f, std::max(a.x, std::max(a.y, a.z)));
}

// Shadow rays from one surface point, and its samples of the sampled lights, traced on first use
// and remembered for the other variants.
class ShadowRays final : public LightVisibility {
 public:
  // `filter` (null: none) decides which hits occlude: alpha (coverage_filter.h). `sampler` (null
  // without sampled lights) draws the emitter samples.
  ShadowRays(const EmbreeScene& scene, const ShadingContext& context,
             std::vector<signed char>& cache, std::uint64_t& counter, bool smoothStart,
             const HitFilter* filter, const LightSampler* sampler)
      : scene_(scene),
        context_(context),
        cache_(cache),
        counter_(counter),
        smoothStart_(smoothStart),
        filter_(filter),
        sampler_(sampler) {}

  // `sample`: the key of the point's sample, from which each shadow ray's key is drawn;
  // `sequence` and `index`: the pixel's Sobol sequence and the sample's index in it;
  // `environment`: the environment light's sample for it (none without one).
  void reset(const SurfacePoint& point, const glm::vec2& uv, const Normal3f& ngWorld, float facing,
             std::uint64_t sample, std::uint64_t sequence, std::uint32_t index,
             const EnvironmentSample& environment = {}) {
    environment_ = environment;
    point_ = &point;
    sample_ = sample;
    sequence_ = sequence;
    index_ = index;
    drawn_ = false;
    uv_ = uv;
    facing_ = facing;
    ng_ = ngWorld;
    epsilon_ = shadowRayEpsilon(point.pWorld);
    started_ = false;
    brdf_.reset();
    std::fill(cache_.begin(), cache_.end(), static_cast<signed char>(-1));
  }

  bool visible(std::size_t k) override {
    if (cache_[k] >= 0) return cache_[k] != 0;
    const PreparedLight& light = context_.lights[k];
    // An environment sample that brings nothing (a black texel) needs no ray.
    bool result = light.type != LightType::kEnvironment || environment_.radiance != glm::vec3(0.f);
    if (result && light.shadows && light.type != LightType::kAmbient) {
      start();
      Ray ray;
      ray.direction = towardsInfinity(light);
      if (!isAtInfinity(light.type)) {  // ambient lights are not tested
        const glm::vec3 d = light.position - start_;
        const float distance = glm::length(d);
        ray.direction = d / distance;
        ray.tfar = distance * (1.f - 1e-4f);
      }
      // Step off the surface on the light's side so the ray cannot hit its own triangle, along
      // the unit world normal raised (world space is Euclidean).
      const float side = dot(ng_, ray.direction) >= 0.f ? 1.f : -1.f;
      ray.origin = start_ + ng_.asVector() * (side * epsilon_);
      ray.key = rayKey(sample_, 1 + k);
      ++counter_;
      result = !(filter_ ? scene_.occluded(ray, *filter_) : scene_.occluded(ray));
    }
    cache_[k] = result ? 1 : 0;
    return result;
  }

  // The point's BRDF-technique sample, from a ray the caller traced (a path's continuation,
  // LightSampler::continuationSample), kept until the next reset; without one the sampler traces
  // one. Each variant's path gives its own: the light sample and the shadow rays stay shared.
  void takeBrdfSample(const EmitterSample& brdf) {
    brdf_ = brdf;
    if (drawn_ && sampler_) sampler_->useBrdfSample(brdf, samples_.brdf);
  }

  const EmitterSamples& emitterSamples() override {
    if (!drawn_ && sampler_) {
      start();
      sampler_->draw(*point_,
                     SampleOrigin{start_, ng_ * facing_, epsilon_, sequence_, index_, sample_},
                     samples_, counter_, brdf_ ? &*brdf_ : nullptr);
    }
    drawn_ = true;
    return samples_;
  }

 private:
  // Only points that a shadow test reaches pay for the smooth start.
  void start() {
    if (started_) return;
    start_ = smoothStart_
                 ? smoothShadowStart(*context_.scene, *context_.transforms, *point_, uv_, facing_)
                 : point_->pWorld;
    started_ = true;
  }

  const EmbreeScene& scene_;
  const ShadingContext& context_;
  std::vector<signed char>& cache_;
  std::uint64_t& counter_;
  const bool smoothStart_;
  const HitFilter* filter_;
  const LightSampler* sampler_;
  const SurfacePoint* point_ = nullptr;
  std::uint64_t sample_ = 0, sequence_ = 0;
  std::uint32_t index_ = 0;
  bool drawn_ = false;
  std::optional<EmitterSample> brdf_;  // takeBrdfSample's
  EmitterSamples samples_;
  glm::vec2 uv_{0.f};
  float facing_ = 1.f;
  Normal3f ng_;
  glm::vec3 start_{0.f};
  bool started_ = false;
  float epsilon_ = 1e-4f;
};

}  // namespace covariant
