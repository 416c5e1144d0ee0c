#pragma once

#include <covariant/geometry/light_sampling.h>
#include <covariant/geometry/punctual_light.h>
#include <covariant/renderer/shading_variant.h>
#include <glm/glm.hpp>
#include "lighting.h"

namespace covariant {

// The type of the light vector a frame takes: float unless a variant computes in double.
template <typename Frame>
struct FrameVector {
  using type = glm::vec3;
};

// The point's two emitter samples (docs/design.md, "Area lights"), each weighted by the power
// heuristic: `toEmitter(sample, l, lightPdf)` sets the unit vector towards the sample's point in
// the variant's space and the light technique's solid-angle density there (the area density
// times distance^2 / cos at the emitter, distance and cosine in the variant's norm);
// `reflect(l, cosNL, brdfPdf)` returns pi f cos (lighting.h's unit) and sets the BRDF
// technique's density, both from the variant's cosines.
template <typename Frame, typename ToEmitter, typename Reflect>
glm::vec3 shadeEmitters(const Frame& frame, LightVisibility& visibility, const ToEmitter& toEmitter,
                        const Reflect& reflect) {
  const EmitterSamples& samples = visibility.emitterSamples();
  glm::vec3 color(0.f);
  for (const EmitterSample* s : {&samples.light, &samples.brdf}) {
    if (!s->present) continue;
    typename FrameVector<Frame>::type l;
    float lightPdf;
    toEmitter(*s, l, lightPdf);
    const float cosNL = static_cast<float>(frame.cosine(l));
    if (!(cosNL > 0.f)) continue;
    float brdfPdf;
    const glm::vec3 piFCos = reflect(l, cosNL, brdfPdf);
    const bool light = s->technique == EmitterSample::Technique::kLight;
    const float other = s->weighted ? (light ? brdfPdf : lightPdf) : 0.f;
    color += misContribution(piFCos, s->radiance, light ? lightPdf : brdfPdf, other);
  }
  return color;
}

// The BRDF technique's density towards l for diffuse and phong, from the variant's cosines.
template <typename Frame, typename Vector>
float phongTechniquePdf(const Frame& frame, const Vector& l, const PreparedMaterial& m,
                        float pSpecular, float cosNL, float& cosNH) {
  decltype(frame.viewCosine()) nh(0), vh(0);
  if (pSpecular > 0.f) frame.halfCosines(l, nh, vh);
  cosNH = static_cast<float>(nh);
  return phongPdf(m, pSpecular, cosNL, cosNH, static_cast<float>(vh));
}

// The environment's term for reflectance piFCos towards its sample: the sample's radiance,
// weighted by the power heuristic against the BRDF technique, whose rays that miss see it too:
// `pdf()` is the BRDF technique's density towards the sample.
template <typename Pdf>
[[gnu::noinline]] glm::vec3 environmentTerm(const glm::vec3& piFCos,
                                            const LightVisibility& visibility, const Pdf& pdf) {
  const EnvironmentSample& e = visibility.environment();
  return piFCos * e.radiance * (e.weighted ? powerHeuristic(e.pdf, pdf()) : 1.f);
}

// The unit vector towards light k in the variant's space and the falloff there, from the
// variant's callables (shadeLights): the environment's (only where Sampled) is this sample's
// direction, whose falloff is 1 and is not set.
template <bool Sampled, typename Vector, typename Lights>
bool toLightK(const PreparedLight& light, std::size_t k, const LightVisibility& visibility,
              const Lights& lights, Vector& l, float& falloff) {
  if constexpr (Sampled) {
    if (light.type == LightType::kEnvironment) {
      lights.toDirection(visibility.environment().toLight, l);
      return true;
    }
  }
  lights.toLight(k, l, falloff);
  return false;
}

// The light loop of a metallic-roughness material (brdf.h): cos(n, v) once per point, then per
// light cos(n, l), cos(n, h) and cos(v, h), all from the frame in the variant's own space. Unlit
// materials (KHR_materials_unlit) are their base colour. Ambient light is weighted by the
// occlusion texture, direct light is not (glTF's occlusionTexture is for indirect light). Kept out
// of line, so that the diffuse and phong loop of every variant stays as compact as it was.
template <bool Sampled, typename Frame, typename Lights>
[[gnu::noinline]] glm::vec3 shadeMetallicRoughness(const ShadingContext& context,
                                                   const SurfacePoint& point,
                                                   const PreparedMaterial& material,
                                                   const Frame& frame, LightVisibility& visibility,
                                                   Lights lights) {
  if (material.unlit) return material.albedo;
  const MetallicRoughness<float> brdf = metallicRoughnessAt(material, point);
  const float cosNV = static_cast<float>(frame.viewCosine());
  glm::vec3 color = material.emission;
  for (std::size_t k = 0; k < context.lights.size(); ++k) {
    const PreparedLight& light = context.lights[k];
    if (light.type == LightType::kAmbient) {
      color += metallicRoughnessAmbient(brdf) * (light.radiance * point.occlusion);
      continue;
    }
    typename FrameVector<Frame>::type l;
    float falloff;
    const bool environment = toLightK<Sampled>(light, k, visibility, lights, l, falloff);
    const float cosNL = static_cast<float>(frame.cosine(l));
    if (!(cosNL > 0.f) || !visibility.visible(k)) continue;
    decltype(frame.viewCosine()) cosNH, cosVH;
    frame.halfCosines(l, cosNH, cosVH);
    const float nh = static_cast<float>(cosNH), vh = static_cast<float>(cosVH);
    const glm::vec3 piFCos = metallicRoughnessReflectance(brdf, cosNL, cosNV, nh, vh);
    color += environment ? environmentTerm(piFCos, visibility,
                                           [&] {
                                             return metallicRoughnessPdf(
                                                 brdf, specularProbability(material, point), cosNL,
                                                 cosNV, nh, vh);
                                           })
                         : piFCos * incident(light, falloff);
  }
  if constexpr (Sampled) {
    const float pSpecular = specularProbability(material, point);
    color += shadeEmitters(frame, visibility, lights.toEmitter,
                           [&](const auto& l, float cosNL, float& pdf) {
                             decltype(frame.viewCosine()) cosNH, cosVH;
                             frame.halfCosines(l, cosNH, cosVH);
                             const float nh = static_cast<float>(cosNH);
                             const float vh = static_cast<float>(cosVH);
                             pdf = metallicRoughnessPdf(brdf, pSpecular, cosNL, cosNV, nh, vh);
                             return metallicRoughnessReflectance(brdf, cosNL, cosNV, nh, vh);
                           });
  }
  return color;
}

// The emitter samples of a diffuse or phong material, out of line so that their loop stays out
// of the compact punctual-light loop.
template <typename Frame, typename ToEmitter>
[[gnu::noinline]] glm::vec3 shadePhongEmitters(const SurfacePoint& point,
                                               const PreparedMaterial& material, const Frame& frame,
                                               LightVisibility& visibility,
                                               const ToEmitter& toEmitter) {
  const float pSpecular = specularProbability(material, point);
  return shadeEmitters(frame, visibility, toEmitter, [&](const auto& l, float cosNL, float& pdf) {
    float cosNH;
    pdf = phongTechniquePdf(frame, l, material, pSpecular, cosNL, cosNH);
    return reflectance(material, cosNL, cosNH);
  });
}

// The diffuse and phong light loop: emission once; ambient adds albedo * radiance; a light is
// shadow-tested only where the surface faces it. Without sampled lights (Sampled false) it is
// the loop of punctual lights alone, with no test for the environment or the emitters.
template <bool Sampled, typename Frame, typename Lights>
glm::vec3 shadePhongLights(const ShadingContext& context, const SurfacePoint& point,
                           const PreparedMaterial& material, const Frame& frame,
                           LightVisibility& visibility, const Lights& lights) {
  glm::vec3 color = material.emission;
  for (std::size_t k = 0; k < context.lights.size(); ++k) {
    const PreparedLight& light = context.lights[k];
    if (light.type == LightType::kAmbient) {
      color += material.albedo * light.radiance;
      continue;
    }
    typename FrameVector<Frame>::type l;
    float falloff;
    const bool environment = toLightK<Sampled>(light, k, visibility, lights, l, falloff);
    const float cosNL = static_cast<float>(frame.cosine(l));
    if (!(cosNL > 0.f) || !visibility.visible(k)) continue;
    const float cosNH = static_cast<float>(frame.halfCosine(l));
    const glm::vec3 piFCos = reflectance(material, cosNL, cosNH);
    color += environment ? environmentTerm(piFCos, visibility,
                                           [&] {
                                             float nh;
                                             return phongTechniquePdf(
                                                 frame, l, material,
                                                 specularProbability(material, point), cosNL, nh);
                                           })
                         : piFCos * incident(light, falloff);
  }
  if constexpr (Sampled)
    color += shadePhongEmitters(point, material, frame, visibility, lights.toEmitter);
  return color;
}

// shadePhongLights with sampled lights, out of line: the loop of a scene without them stays
// the compact one that is inlined into each variant.
template <typename Frame, typename Lights>
[[gnu::noinline]] glm::vec3 shadeSampledPhongLights(const ShadingContext& context,
                                                    const SurfacePoint& point,
                                                    const PreparedMaterial& material,
                                                    const Frame& frame, LightVisibility& visibility,
                                                    Lights lights) {
  return shadePhongLights<true>(context, point, material, frame, visibility, lights);
}

// A variant's three callables, in its own space (shadeLights), copied into the out-of-line
// loops that take them: a closure passed by reference would have to be stored on the stack at
// every point, also where that loop is not called (20 instructions a point in `model`).
template <typename ToLight, typename ToDirection, typename ToEmitter>
struct LightVectors {
  ToLight toLight;
  ToDirection toDirection;
  ToEmitter toEmitter;
};

// What stands for toDirection and toEmitter in a loop without sampled lights, which never calls
// them.
struct NoLightVectors {};

// The light loop every variant shares, so that they differ only in how they get the cosines and
// the falloff: the material is the instance's, its albedo times the point's colour (vertex colour
// and texture), its emission (times the emission texture) added once. `frame` answers cosine(l)
// and halfCosine(l) (shading_math.h), in float or double; `toLight(k, l, falloff)` sets the unit
// vector towards punctual or directional light k in the variant's space (unit in that space's
// norm) and what the light's radiance is multiplied by there: 1 for directional lights, 1/d^2
// with d the world distance for point lights, times the cone's attenuation for spot lights
// (punctual_light.h). `toDirection(w, l)` sets l towards the unit world direction w (the
// environment's sample, a directional light of this sample's radiance, weighted against the BRDF
// technique: environmentTerm); `toEmitter` is shadeEmitters', for the emitter samples. Out
// parameters rather than a returned struct: GCC spilled the struct through the stack, which cost
// a third of the shading time. The loops are specialised once per point on whether the scene
// has sampled lights, so that a scene of punctual lights pays nothing for them, and
// metallic-roughness materials take their own loop, so that diffuse and phong pay nothing for
// its extra cosines.
template <typename Frame, typename ToLight, typename ToDirection, typename ToEmitter>
glm::vec3 shadeLights(const ShadingContext& context, const SurfacePoint& point, const Frame& frame,
                      LightVisibility& visibility, const ToLight& toLight,
                      const ToDirection& toDirection, const ToEmitter& toEmitter) {
  const PreparedMaterial material = emittedAt(context, point);
  if (!context.sampledLights) {
    const LightVectors<ToLight, NoLightVectors, NoLightVectors> lights{toLight, {}, {}};
    if (material.type == MaterialType::kPbr)
      return shadeMetallicRoughness<false>(context, point, material, frame, visibility, lights);
    return shadePhongLights<false>(context, point, material, frame, visibility, lights);
  }
  const LightVectors<ToLight, ToDirection, ToEmitter> lights{toLight, toDirection, toEmitter};
  if (material.type == MaterialType::kPbr)
    return shadeMetallicRoughness<true>(context, point, material, frame, visibility, lights);
  return shadeSampledPhongLights(context, point, material, frame, visibility, lights);
}

// The world-space vector towards a punctual or directional light from the surface point pWorld
// and the falloff there (the reference's arithmetic).
inline void worldLightDirection(const PreparedLight& light, const glm::vec3& pWorld, glm::vec3& l,
                                float& falloff) {
  if (light.type == LightType::kDirectional) {  // ambient lights never get here
    l = light.toLight;
    falloff = 1.f;
    return;
  }
  const glm::vec3 d = light.position - pWorld;
  const float distanceSquared = glm::dot(d, d);
  l = d / std::sqrt(distanceSquared);
  falloff = inverseSquareFalloff(distanceSquared);
  if (light.type == LightType::kSpot)
    falloff *= spotAttenuation(-glm::dot(l, light.spotAxis), light.coneScale, light.coneOffset);
}

// The world-space vector towards an emitter sample and the light technique's solid-angle density
// at pWorld (the reference's arithmetic); a light at infinity gives both as they are.
inline void worldEmitterDirection(const EmitterSample& sample, const glm::vec3& pWorld,
                                  glm::vec3& l, float& lightPdf) {
  if (sample.atInfinity) {
    l = glm::vec3(sample.position);
    lightPdf = sample.lightPdf;
    return;
  }
  const glm::vec3 d(sample.position - glm::dvec3(pWorld));
  const float distanceSquared = glm::dot(d, d);
  l = d / std::sqrt(distanceSquared);
  lightPdf = solidAnglePdf(sample.lightPdf, distanceSquared, glm::dot(sample.normal, l));
}

// shadeLights with world-space light vectors, for the variants whose frame is in world space.
template <typename Frame>
glm::vec3 shadeWorldLights(const ShadingContext& context, const SurfacePoint& point,
                           const Frame& frame, LightVisibility& visibility) {
  return shadeLights(
      context, point, frame, visibility,
      [&](std::size_t k, glm::vec3& l, float& falloff) {
        worldLightDirection(context.lights[k], point.pWorld, l, falloff);
      },
      [](const glm::vec3& w, glm::vec3& l) { l = w; },
      [&](const EmitterSample& sample, glm::vec3& l, float& lightPdf) {
        worldEmitterDirection(sample, point.pWorld, l, lightPdf);
      });
}

}  // namespace covariant
