#include "light_selection.h"

#include <covariant/geometry/luminance.h>
#include <covariant/renderer/environment_light.h>

#include <algorithm>
#include <cmath>
#include <glm/gtc/constants.hpp>

namespace covariant {

namespace {

// The environment's mean luminance over the sphere, from a spherical Fibonacci set of directions:
// an estimate for choosing lights, not a light's value.
float meanLuminance(const EnvironmentLight& environment) {
  constexpr int kDirections = 256;
  const double golden = glm::pi<double>() * (3.0 - std::sqrt(5.0));
  double sum = 0.0;
  for (int i = 0; i < kDirections; ++i) {
    const double y = 1.0 - (2.0 * i + 1.0) / kDirections;
    const double r = std::sqrt(std::max(0.0, 1.0 - y * y));
    const glm::dvec3 d(r * std::cos(golden * i), y, r * std::sin(golden * i));
    sum += relativeLuminance(environment.radiance(d));
  }
  return static_cast<float>(sum / kDirections);
}

}  // namespace

LightSelection::LightSelection(const ShadingContext& context, const AreaLights* areas,
                               LightTechniques techniques)
    : context_(context) {
  const bool sampled = techniques != LightTechniques::kBrdfOnly;
  for (std::size_t k = 0; k < context.lights.size(); ++k) {
    const LightType type = context.lights[k].type;
    if (type == LightType::kAmbient || (type == LightType::kEnvironment && !sampled)) continue;
    candidates_.push_back(k);
  }
  if (context.environment) environment_ = glm::pi<float>() * meanLuminance(*context.environment);
  if (areas && !areas->empty() && sampled) {
    candidates_.push_back(context.lights.size());
    emitters_ = areas->estimate();
  }
  weights_.resize(candidates_.size());
}

float LightSelection::estimate(std::size_t candidate, const glm::vec3& p,
                               const glm::vec3& n) const {
  if (candidate == context_.lights.size()) {
    // The emitters' power seen from their power's centre, at most a hemisphere of their mean
    // radiance, by the cosine towards that centre (a light behind the surface brings nothing).
    const glm::dvec3 d = emitters_.centre - glm::dvec3(p);
    const double distanceSquared = std::max(glm::dot(d, d), 1e-12);
    const double cosine = std::max(0.0, glm::dot(glm::dvec3(n), d) / std::sqrt(distanceSquared));
    return static_cast<float>(cosine *
                              std::min(emitters_.power / (glm::pi<double>() * distanceSquared),
                                       glm::pi<double>() * emitters_.radiance));
  }
  const PreparedLight& light = context_.lights[candidate];
  // The environment's hemisphere above the surface: all of it or none as n faces up or down
  // would be the sky's, an even share is the estimate for any environment.
  if (light.type == LightType::kEnvironment) return 0.5f * environment_;
  const float lum = relativeLuminance(light.radiance);
  if (!isPositional(light.type)) return lum * std::max(0.f, glm::dot(n, light.toLight));
  const glm::vec3 d = light.position - p;
  const float distanceSquared = std::max(glm::dot(d, d), 1e-12f);
  return lum * std::max(0.f, glm::dot(n, d)) / (distanceSquared * std::sqrt(distanceSquared));
}

LightChoice LightSelection::choose(const glm::vec3& p, const glm::vec3& normal, double u) const {
  const std::size_t count = candidates_.size();
  double total = 0.0;
  for (std::size_t i = 0; i < count; ++i)
    total += weights_[i] = std::max(estimate(candidates_[i], p, normal), 0.f);
  // Half by the estimate, half uniform: a light the estimate misjudges is still chosen often.
  for (std::size_t i = 0; i < count; ++i)
    weights_[i] = static_cast<float>(
        (total > 0.0 ? 0.5 * weights_[i] / total : 0.5 / double(count)) + 0.5 / double(count));
  LightChoice out;
  std::size_t chosen = count - 1;
  double below = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    if (u < below + weights_[i]) {
      chosen = i;
      break;
    }
    below += weights_[i];
  }
  out.light = candidates_[chosen];
  out.probability = weights_[chosen];
  for (std::size_t i = 0; i < count; ++i) {
    if (candidates_[i] == context_.lights.size())
      out.emitters = weights_[i];
    else if (context_.lights[candidates_[i]].type == LightType::kEnvironment)
      out.environment = weights_[i];
  }
  return out;
}

}  // namespace covariant
