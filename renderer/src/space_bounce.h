#pragma once

// A path's continuation drawn in a shading space (docs/design.md, "Every bounce in every space"):
// the material's lobe sampled in the local coordinates of the space's sampling frame
// (sampling_frame.h), which are the same numbers in every space that builds the world frame,
// then laid out in the space, mapped to world for the ray, and weighed with the space's own
// cosines (shading_math.h's frames), as the light loop weighs the BRDF technique.

#include <covariant/geometry/brdf_sampling.h>
#include <covariant/renderer/shading_variant.h>

#include "light_loop.h"
#include "lighting.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>

namespace covariant {

// The local direction (z along the normal) drawn from the lobe `lobe` chooses, the specular one
// with probability pSpecular (Blinn-Phong half vectors, GGX visible normals), else the cosine
// lobe, for the view's unit local coordinates vLocal; zero where the lobe makes no direction (a
// view below the surface, a half vector facing away from it), as brdf_sampling.h's pdfs count it.
template <typename T>
Vec3T<T> localBrdfDirection(const PreparedMaterial& m, const SurfacePoint& point,
                            const Vec3T<T>& vLocal, float pSpecular,
                            const glm::tvec2<T, glm::defaultp>& u, T lobe) {
  if (!(lobe < T(pSpecular))) return cosineHemisphereDirection(u);
  if (!(vLocal.z > T(0))) return Vec3T<T>(T(0));
  const Vec3T<T> h = m.type == MaterialType::kPbr
                         ? ggxVisibleNormal(T(metallicRoughnessAt(m, point).alpha), vLocal, u)
                         : blinnPhongHalfVector(T(m.shininess), u);
  if (!(glm::dot(vLocal, h) > T(0))) return Vec3T<T>(T(0));
  return reflectAbout(vLocal, h);
}

// pi f cos towards l (unit in the frame's norm) and the BRDF technique's density there, both from
// the frame's cosines, as the light loop evaluates the BRDF technique (light_loop.h).
template <typename Frame, typename Vector>
glm::vec3 reflectedTowards(const PreparedMaterial& m, const SurfacePoint& point, const Frame& frame,
                           const Vector& l, float pSpecular, float cosNL, float& pdf) {
  if (m.type != MaterialType::kPbr) {
    float cosNH;
    pdf = phongTechniquePdf(frame, l, m, pSpecular, cosNL, cosNH);
    return reflectance(m, cosNL, cosNH);
  }
  const MetallicRoughness<float> brdf = metallicRoughnessAt(m, point);
  const float cosNV = static_cast<float>(frame.viewCosine());
  decltype(frame.viewCosine()) nh, sin2, vh;
  frame.halfCosines(l, nh, sin2, vh);
  const float cosNH = static_cast<float>(nh), sin2NH = static_cast<float>(sin2);
  const float cosVH = static_cast<float>(vh);
  pdf = metallicRoughnessPdf(brdf, pSpecular, cosNL, cosNV, cosNH, sin2NH, cosVH);
  return metallicRoughnessReflectance(brdf, cosNL, cosNV, cosNH, sin2NH, cosVH);
}

// The continuation of a path from `point`, drawn in a space: `frame` answers the space's cosines,
// vLocal is the unit view vector's coordinates in the space's sampling frame and `seam` that
// frame's (SamplingFrame::seam); toSpace(local, l, world) lays the local direction out in the
// space as l (unit in its norm) and maps it to the unit world direction `world`. The margin is
// the nearest of the decisions the sample made: the frame's seam, the lobe choice, the view's
// horizon for the specular lobe, and the direction's.
template <typename Frame, typename T, typename ToSpace>
BounceSample bounceInSpace(const ShadingContext& context, const SurfacePoint& point,
                           const Frame& frame, const Vec3T<T>& vLocal, double seam,
                           const BounceRandom& u, const ToSpace& toSpace) {
  BounceSample out;
  const PreparedMaterial m = materialAt(context, point);
  if (m.unlit) return out;  // unlit surfaces show their colour and reflect nothing
  const float pSpecular = specularProbability(m, point);
  out.margin = seam;
  if (pSpecular > 0.f && pSpecular < 1.f)
    out.margin = std::min(out.margin, std::abs(u.lobe - double(pSpecular)));
  if (u.lobe < double(pSpecular)) out.margin = std::min(out.margin, std::abs(double(vLocal.z)));
  const Vec3T<T> local = localBrdfDirection(m, point, vLocal, pSpecular,
                                            glm::tvec2<T, glm::defaultp>(u.direction), T(u.lobe));
  if (!(glm::dot(local, local) > T(0))) return out;
  Vec3T<T> l;
  glm::dvec3 world;
  toSpace(local, l, world);
  const float cosNL = static_cast<float>(frame.cosine(l));
  out.margin = std::min(out.margin, std::abs(double(cosNL)));
  if (!(cosNL > 0.f)) return out;
  float pdf = 0.f;
  const glm::vec3 piFCos = reflectedTowards(m, point, frame, l, pSpecular, cosNL, pdf);
  if (!(pdf > 0.f)) return out;
  out.present = true;
  out.direction = world;
  out.pdf = pdf;
  out.weight = piFCos / (glm::pi<float>() * pdf);  // lighting.h's pi f cos, over pi pdf
  return out;
}

}  // namespace covariant
