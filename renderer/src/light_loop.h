#pragma once

#include <covariant/renderer/shading_variant.h>
#include <glm/glm.hpp>
#include "lighting.h"

namespace covariant {

// The light loop every variant shares, so that they differ only in
// how they get cos(n, l), cos(n, h) and the squared distance: the material is the instance's, its
// albedo times the point's colour (vertex colour and texture), its emission (times the emission
// texture) added once; ambient adds albedo * radiance;
// a light is shadow-tested only where the surface faces it. `frame` answers cosine(l) and
// halfCosine(l) (shading_math.h), in float or double; `toLight(k, l, distanceSquared)` sets the
// unit vector towards light k in the variant's space (unit in that space's norm) and the squared
// world distance that a point light's falloff divides by (1 for directional lights). Out parameters
// rather than a returned struct: GCC spilled the struct through the stack, which cost a third of
// the shading time.
template <typename Frame, typename ToLight>
glm::vec3 shadeLights(const ShadingContext& context, const SurfacePoint& point, const Frame& frame,
                      LightVisibility& visibility, const ToLight& toLight) {
  PreparedMaterial material = context.materials[context.scene->instances[point.instance].material];
  material.albedo *= point.color;
  material.emission *= point.emissive;
  glm::vec3 color = material.emission;
  for (std::size_t k = 0; k < context.lights.size(); ++k) {
    const PreparedLight& light = context.lights[k];
    if (light.type == LightType::kAmbient) {
      color += material.albedo * light.radiance;
      continue;
    }
    glm::vec3 l;
    float distanceSquared;
    toLight(k, l, distanceSquared);
    const float cosNL = static_cast<float>(frame.cosine(l));
    if (!(cosNL > 0.f) || !visibility.visible(k)) continue;
    const float cosNH = static_cast<float>(frame.halfCosine(l));
    color += reflectance(material, cosNL, cosNH) * incident(light, distanceSquared);
  }
  return color;
}

// The world-space light vector from the surface point pWorld (the reference's arithmetic).
inline void worldLightDirection(const PreparedLight& light, const glm::vec3& pWorld, glm::vec3& l,
                                float& distanceSquared) {
  if (light.type != LightType::kPoint) {
    l = light.toLight;
    distanceSquared = 1.f;
    return;
  }
  const glm::vec3 d = light.position - pWorld;
  distanceSquared = glm::dot(d, d);
  l = d / std::sqrt(distanceSquared);
}

// shadeLights with world-space light vectors, for the variants whose frame is in world space.
template <typename Frame>
glm::vec3 shadeWorldLights(const ShadingContext& context, const SurfacePoint& point,
                           const Frame& frame, LightVisibility& visibility) {
  return shadeLights(context, point, frame, visibility,
                     [&](std::size_t k, glm::vec3& l, float& distanceSquared) {
                       worldLightDirection(context.lights[k], point.pWorld, l, distanceSquared);
                     });
}

}  // namespace covariant
