#pragma once

#include <covariant/renderer/shading_variant.h>
#include <glm/glm.hpp>

namespace covariant {

// The reflectance model, written in terms of the two cosines every variant computes in its own
// space, so that the variants differ only in how they get those numbers:
//   diffuse: albedo max(0, n.l);  phong (Blinn): + specular max(0, n.h)^shininess when n.l > 0.
inline glm::vec3 reflectance(const PreparedMaterial& m, float cosNL, float cosNH) {
  if (!(cosNL > 0.f)) return glm::vec3(0.f);
  glm::vec3 result = m.albedo * cosNL;
  if (m.type == MaterialType::kPhong && cosNH > 0.f) result += m.specular * std::pow(cosNH, m.shininess);
  return result;
}

// Irradiance scale of a light at squared distance d2 (point lights fall off as 1/d^2).
inline glm::vec3 incident(const PreparedLight& light, float distanceSquared) {
  return light.type == LightType::kPoint ? light.radiance / distanceSquared : light.radiance;
}

}  // namespace covariant
