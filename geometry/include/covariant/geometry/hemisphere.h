#pragma once

// Cosine-weighted directions about a unit normal (Malley's method: a uniform point of the unit
// disc lifted onto the hemisphere), pdf cos / pi, laid out in the world sampling frame
// (sampling_frame.h).

#include <covariant/geometry/sampling_frame.h>

#include <cmath>
#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>

namespace covariant {

// The direction of [0, 1)^2 point u, cosine-distributed about the unit normal n.
inline glm::dvec3 cosineHemisphereDirection(glm::dvec2 u, const glm::dvec3& n) {
  const double r = std::sqrt(u.x), phi = glm::two_pi<double>() * u.y;
  const double x = r * std::cos(phi), y = r * std::sin(phi);
  return fromSamplingFrame(worldSamplingFrame(n),
                           glm::dvec3(x, y, std::sqrt(std::max(0.0, 1.0 - u.x))));
}

// Its solid-angle density: max(0, cos(n, d)) / pi for a unit d.
inline double cosineHemispherePdf(const glm::dvec3& n, const glm::dvec3& d) {
  return std::max(0.0, glm::dot(n, d)) / glm::pi<double>();
}

}  // namespace covariant
