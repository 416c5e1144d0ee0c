#pragma once

// Sampling the BRDFs of brdf.h and lighting.h, one function per equation, float or double as
// brdf.h. Directions are drawn in a local frame with the shading normal on +z (sampling_frame.h
// lays them out in the caller's space); every pdf is written in the cosines n.l, n.h, v.h and n.v
// that each shading space computes its own way, so that a variant evaluates the pdf of a world
// sample in its own space exactly as it evaluates the BRDF.

#include <covariant/geometry/brdf.h>
#include <covariant/geometry/luminance.h>
#include <covariant/geometry/normal_matrix.h>
#include <covariant/geometry/sampling_frame.h>

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>

namespace covariant {

// The local direction d (z along n) in the world frame of the unit n (sampling_frame.h):
// d.x t + d.y b + d.z n.
template <typename T>
Vec3T<T> fromLocal(const Vec3T<T>& n, const Vec3T<T>& d) {
  return fromSamplingFrame(worldSamplingFrame(n), d);
}

// A uniform point of the unit disk, polar map: r = sqrt(u0), phi = 2 pi u1.
template <typename T>
glm::tvec2<T, glm::defaultp> uniformDiskPoint(const glm::tvec2<T, glm::defaultp>& u) {
  const T r = std::sqrt(u.x);
  const T phi = T(2) * glm::pi<T>() * u.y;
  return {r * std::cos(phi), r * std::sin(phi)};
}

// Malley's method: a disk point lifted to the hemisphere has density cos(theta) / pi.
template <typename T>
Vec3T<T> cosineHemisphereDirection(const glm::tvec2<T, glm::defaultp>& u) {
  const glm::tvec2<T, glm::defaultp> p = uniformDiskPoint(u);
  return {p.x, p.y, std::sqrt(std::max(T(0), T(1) - p.x * p.x - p.y * p.y))};
}

// The cosine-weighted hemisphere's pdf in solid angle: max(0, n.l) / pi.
template <typename T>
T cosineHemispherePdf(T cosNL) {
  return cosNL > T(0) ? cosNL / glm::pi<T>() : T(0);
}

// A GGX microfacet normal drawn from the distribution of normals visible from v (Heitz 2018,
// "Sampling the GGX Distribution of Visible Normals", as pbrt-v4's Sample_wm, isotropic): v
// stretched to the hemisphere configuration, a disk point warped towards v's projection, lifted
// and stretched back. vLocal: unit, z >= 0.
template <typename T>
Vec3T<T> ggxVisibleNormal(T alpha, const Vec3T<T>& vLocal, const glm::tvec2<T, glm::defaultp>& u) {
  const Vec3T<T> vh = glm::normalize(Vec3T<T>(alpha * vLocal.x, alpha * vLocal.y, vLocal.z));
  const Vec3T<T> t1 =
      vh.z < T(0.99999) ? glm::normalize(Vec3T<T>(-vh.y, vh.x, T(0))) : Vec3T<T>(T(1), T(0), T(0));
  const Vec3T<T> t2 = glm::cross(vh, t1);
  glm::tvec2<T, glm::defaultp> p = uniformDiskPoint(u);
  const T s = (T(1) + vh.z) / T(2);
  p.y = (T(1) - s) * std::sqrt(std::max(T(0), T(1) - p.x * p.x)) + s * p.y;
  const T pz = std::sqrt(std::max(T(0), T(1) - p.x * p.x - p.y * p.y));
  const Vec3T<T> nh = p.x * t1 + p.y * t2 + pz * vh;
  return glm::normalize(Vec3T<T>(alpha * nh.x, alpha * nh.y, std::max(T(1e-6), nh.z)));
}

// The mirror direction of v about the unit h: 2 (v.h) h - v.
template <typename T>
Vec3T<T> reflectAbout(const Vec3T<T>& v, const Vec3T<T>& h) {
  return T(2) * glm::dot(v, h) * h - v;
}

// The pdf in solid angle of l = reflect(v, h) with h from ggxVisibleNormal: D_v(h) / (4 v.h),
// D_v(h) = G1(v) max(0, v.h) D(h) / (n.v). With G1(v) = 2 (n.v) Lambda-factor (brdf.h's
// smithVisibilityFactor) this is smithVisibilityFactor(v) D(h) / 2, in the cosines (and sin^2(n,
// h)) alone.
template <typename T>
T ggxVisibleNormalPdf(T alpha, T cosNV, T cosNH, T sin2NH, T cosVH) {
  if (!(cosNV > T(0)) || !(cosVH > T(0))) return T(0);
  return smithVisibilityFactor(alpha, cosNV, cosVH) * ggxDistribution(alpha, cosNH, sin2NH) / T(2);
}

// A Blinn-Phong half vector with density (s + 1) / (2 pi) (n.h)^s over the hemisphere of h:
// cos(theta_h) = u0^(1 / (s + 1)), phi = 2 pi u1.
template <typename T>
Vec3T<T> blinnPhongHalfVector(T shininess, const glm::tvec2<T, glm::defaultp>& u) {
  const T cosTheta = std::pow(u.x, T(1) / (shininess + T(1)));
  const T sinTheta = std::sqrt(std::max(T(0), T(1) - cosTheta * cosTheta));
  const T phi = T(2) * glm::pi<T>() * u.y;
  return {sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta};
}

// Its pdf for l = reflect(v, h) in solid angle: (s + 1) / (2 pi) (n.h)^s / (4 v.h).
template <typename T>
T blinnPhongPdf(T shininess, T cosNH, T cosVH) {
  if (!(cosNH > T(0)) || !(cosVH > T(0))) return T(0);
  return (shininess + T(1)) / (T(2) * glm::pi<T>()) * std::pow(cosNH, shininess) / (T(4) * cosVH);
}

// A lobe chosen with probability `specular`, the other with 1 - specular: the mixture's pdf.
template <typename T>
T lobeMixturePdf(T specular, T specularPdf, T diffusePdf) {
  return specular * specularPdf + (T(1) - specular) * diffusePdf;
}

// The probability of the specular lobe from the lobes' weights (their luminances), at least
// kMinSpecularLobe where there is a specular lobe at all, so that a dim highlight of a bright
// diffuse surface is still drawn by the BRDF now and then.
template <typename T>
inline constexpr T kMinSpecularLobe = T(0.1);

template <typename T>
T specularLobeProbability(T specularWeight, T diffuseWeight) {
  if (!(specularWeight > T(0))) return T(0);
  if (!(diffuseWeight > T(0))) return T(1);
  const T p = specularWeight / (specularWeight + diffuseWeight);
  return std::clamp(p, kMinSpecularLobe<T>, T(1) - kMinSpecularLobe<T>);
}

// The metallic-roughness material's lobe weights at normal incidence: specular mix(0.04,
// baseColor, metallic) (brdf.h's Fresnel at v.h = 1), diffuse (1 - metallic) 0.96 baseColor.
template <typename T>
T metallicRoughnessSpecularProbability(const MetallicRoughness<T>& m) {
  const Vec3T<T> f0 = glm::mix(Vec3T<T>(kDielectricF0<T>), m.baseColor, m.metallic);
  const T diffuse = (T(1) - m.metallic) * (T(1) - kDielectricF0<T>)*relativeLuminance(m.baseColor);
  return specularLobeProbability(relativeLuminance(f0), diffuse);
}

// The power heuristic with beta 2 (Veach 1997): the weight of technique a, f_a^2 / (f_a^2 + f_b^2)
// for the pdfs of the two techniques at the sample.
template <typename T>
T powerHeuristic(T pdfA, T pdfB) {
  const T a = pdfA * pdfA, b = pdfB * pdfB;
  return a + b > T(0) ? a / (a + b) : T(0);
}

}  // namespace covariant
