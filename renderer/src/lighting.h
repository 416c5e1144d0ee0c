#pragma once

#include <covariant/renderer/shading_variant.h>
#include <glm/glm.hpp>

namespace covariant {

// The reflectance model, written in terms of the two cosines every variant computes in its own
// space, so that the variants differ only in how they get those numbers:
//   (albedo + specular max(0, n.h)^shininess) max(0, n.l)
// Blinn-Phong as a BRDF times the cosine, as pbrt and Mitsuba write it. The cosine also makes it
// continuous where n.l crosses 0: a specular term switched on at n.l > 0 jumps there, and a
// light in the plane of a face (n.l = 0 up to rounding) then turned rounding into speckle that
// differed between variants by the whole specular colour.
inline glm::vec3 reflectance(const PreparedMaterial& m, float cosNL, float cosNH) {
  if (!(cosNL > 0.f)) return glm::vec3(0.f);
  glm::vec3 result = m.albedo;
  if (m.type == MaterialType::kPhong && cosNH > 0.f)
    result += m.specular * std::pow(cosNH, m.shininess);
  return result * cosNL;
}

// Irradiance scale of a light at squared distance d2 (point lights fall off as 1/d^2).
inline glm::vec3 incident(const PreparedLight& light, float distanceSquared) {
  return light.type == LightType::kPoint ? light.radiance / distanceSquared : light.radiance;
}

}  // namespace covariant
