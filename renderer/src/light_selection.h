#pragma once

// One light per path vertex (docs/design.md, "One light per vertex"), as Cycles picks one: the
// vertex's next-event estimation goes to one of its lights (each directional, point or spot
// light, the environment's sample, the emitters' light sample), drawn with a probability from a
// world-space estimate of what each brings to the vertex, and divides by that probability. A
// world-space decision from the vertex's world point and geometric normal alone, so that every
// variant makes it alike.

#include <covariant/renderer/render_settings.h>
#include <covariant/renderer/shading_variant.h>

#include "area_lights.h"

#include <cstddef>
#include <glm/glm.hpp>
#include <vector>

namespace covariant {

// The light a vertex samples, and the probabilities the BRDF technique's sample of the
// environment or of an emitter is weighted with (multiple importance sampling counts the light
// technique's density times the probability of choosing that light).
struct LightChoice {
  std::size_t light = 0;    // an index of ShadingContext::lights, or lights.size(): the emitters
  float probability = 1.f;  // of choosing it
  float environment = 0.f;  // of choosing the environment
  float emitters = 0.f;     // of choosing the emitters' light sample
};

class LightSelection {
 public:
  // `areas` null or empty: no emitters; the environment and the emitters are candidates only
  // where the light technique samples them.
  LightSelection(const ShadingContext& context, const AreaLights* areas,
                 LightTechniques techniques);

  // Whether there is more than one light to choose from (else nothing to choose).
  bool chooses() const { return candidates_.size() > 1; }
  // The light of the vertex at world point `p` whose unit world geometric normal on the lit
  // side is `n`, from the uniform number u.
  LightChoice choose(const glm::vec3& p, const glm::vec3& n, double u) const;

 private:
  float estimate(std::size_t candidate, const glm::vec3& p, const glm::vec3& n) const;

  const ShadingContext& context_;
  std::vector<std::size_t> candidates_;  // lights that are sampled, then lights.size(): emitters
  float environment_ = 0.f;  // pi times the environment's mean luminance: a facing irradiance
  AreaLights::Estimate emitters_;
  mutable std::vector<float> weights_;  // scratch, per candidate
};

}  // namespace covariant
