#pragma once

#include <covariant/geometry/brdf.h>
#include <covariant/geometry/brdf_sampling.h>
#include <covariant/renderer/shading_variant.h>
#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>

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

// What a punctual or directional light delivers to a surface facing it: its radiance times the
// falloff the variant computed in its own space (1 for directional lights, 1/d^2 for point
// lights, times the cone's attenuation for spot lights).
inline glm::vec3 incident(const PreparedLight& light, float falloff) {
  return light.radiance * falloff;
}

// The metallic-roughness material at a point: the base colour (albedo times vertex colour and
// texture) and the factors times the metallic-roughness texture.
inline MetallicRoughness<float> metallicRoughnessAt(const PreparedMaterial& m,
                                                    const SurfacePoint& point) {
  return metallicRoughness(m.albedo, m.metallic * point.metallic, m.roughness * point.roughness);
}

// The glTF BRDF times the cosine, in the unit of lighting.h's diffuse and phong: lights carry
// irradiance in units of pi lux (scene.h, kLuxPerLightIntensity), so f cos(n, l) is scaled by pi.
inline glm::vec3 metallicRoughnessReflectance(const MetallicRoughness<float>& m, float cosNL,
                                              float cosNV, float cosNH, float sin2NH, float cosVH) {
  return metallicRoughnessBrdf(m, cosNL, cosNV, cosNH, sin2NH, cosVH) * (glm::pi<float>() * cosNL);
}

// The instance's material at a point: its albedo times the point's colour (vertex colour and
// texture), its emission times the emission texture.
inline PreparedMaterial materialAt(const ShadingContext& context, const SurfacePoint& point) {
  PreparedMaterial material = context.materials[context.scene->instances[point.instance].material];
  material.albedo *= point.color;
  material.emission *= point.emissive;
  return material;
}

// materialAt, with the emission of a sampled light (an emitting mesh, area_lights.h) left out
// from the first bounce of a path on: next-event estimation at the previous vertex counted it.
inline PreparedMaterial emittedAt(const ShadingContext& context, const SurfacePoint& point) {
  PreparedMaterial material = materialAt(context, point);
  if (point.depth > 0 && context.sampledLights) {
    const Instance& instance = context.scene->instances[point.instance];
    if (context.scene->prototypes[instance.prototype].kind == PrototypeKind::kTriangles)
      material.emission = glm::vec3(0.f);
  }
  return material;
}

// The probability that the BRDF technique draws from the specular lobe (brdf_sampling.h): by the
// lobes' weights, 0 for diffuse materials. A material property, the same in every space.
inline float specularProbability(const PreparedMaterial& m, const SurfacePoint& point) {
  if (m.type == MaterialType::kPbr)
    return metallicRoughnessSpecularProbability(metallicRoughnessAt(m, point));
  if (m.type == MaterialType::kPhong)
    return specularLobeProbability(relativeLuminance(m.specular), relativeLuminance(m.albedo));
  return 0.f;
}

// The BRDF technique's pdf in solid angle for diffuse and phong, from the variant's cosines: the
// mixture of the Blinn-Phong lobe (probability pSpecular) and the cosine lobe.
inline float phongPdf(const PreparedMaterial& m, float pSpecular, float cosNL, float cosNH,
                      float cosVH) {
  const float diffuse = cosineHemispherePdf(cosNL);
  if (!(pSpecular > 0.f)) return diffuse;
  return lobeMixturePdf(pSpecular, blinnPhongPdf(m.shininess, cosNH, cosVH), diffuse);
}

// The same for the metallic-roughness material: GGX visible normals, and the cosine lobe.
inline float metallicRoughnessPdf(const MetallicRoughness<float>& m, float pSpecular, float cosNL,
                                  float cosNV, float cosNH, float sin2NH, float cosVH) {
  return lobeMixturePdf(pSpecular, ggxVisibleNormalPdf(m.alpha, cosNV, cosNH, sin2NH, cosVH),
                        cosineHemispherePdf(cosNL));
}

// One emitter sample's MIS-weighted contribution, (pi f cos) Le w / (pi p_own), with the power
// heuristic's w between the technique that drew it and the other one: pi f cos is what
// reflectance() returns (lights carry pi lux, scene.h), an emitter's radiance is plain.
inline glm::vec3 misContribution(const glm::vec3& piFCos, const glm::vec3& radiance, float ownPdf,
                                 float otherPdf) {
  if (!(ownPdf > 0.f)) return glm::vec3(0.f);
  return piFCos * radiance * (powerHeuristic(ownPdf, otherPdf) / (glm::pi<float>() * ownPdf));
}

}  // namespace covariant
