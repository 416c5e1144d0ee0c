#pragma once

// The glTF 2.0 metallic-roughness BRDF of the specification's Appendix B, one function per
// equation, written in terms of the four cosines n.l, n.v, n.h and v.h and nothing else (with
// sin^2(n, h), the fifth number GGX needs near its peak: ggxDistribution), so that
// each shading space computes those numbers its own way (world vectors, the metric G in modeling
// space, clipping space) and then runs this very code. Templated on the scalar: the renderer
// runs it in float, the tests in double. The Smith masking-shadowing function is the separable
// one (a product of one factor for l and one for v), not the height-correlated form.

#include <covariant/geometry/normal_matrix.h>

#include <cmath>
#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>

namespace covariant {

// The dielectric Fresnel reflectance at normal incidence, ior 1.5: ((1 - 1.5) / (1 + 1.5))^2.
template <typename T>
inline constexpr T kDielectricF0 = T(0.04);

// The smallest GGX alpha evaluated: at alpha = 0 the distribution is a delta and D, V divide by
// zero (the specification asks for a small positive clamp). roughness 0.03 squares to ~1e-3.
template <typename T>
inline constexpr T kMinGgxAlpha = T(1e-3);

// alpha = roughness^2 (the perceptual roughness squared), clamped away from 0.
template <typename T>
T ggxAlpha(T roughness) {
  const T alpha = roughness * roughness;
  return alpha > kMinGgxAlpha<T> ? alpha : kMinGgxAlpha<T>;
}

// Trowbridge-Reitz/GGX: D = alpha^2 chi+(n.h) / (pi ((n.h)^2 (alpha^2 - 1) + 1)^2), with the
// denominator's bracket written as the same number sin^2 + alpha^2 cos^2 of the angle (n, h):
// near the peak of a smooth lobe sin^2 is ~alpha^2 (6e-6 at roughness 0.05), which 1 - cos^2 from
// a float cosine resolves only to float's eps (4 % of D there); each space passes sin2NH
// computed without that cancellation (sineSquaredFromChord, sineSquaredFromCosine).
template <typename T>
T ggxDistribution(T alpha, T cosNH, T sin2NH) {
  if (!(cosNH > T(0))) return T(0);
  const T a2 = alpha * alpha;
  const T d = sin2NH + a2 * cosNH * cosNH;
  return a2 / (glm::pi<T>() * d * d);
}

// One factor of the separable Smith visibility: chi+(h.x) / (|n.x| + sqrt(alpha^2 + (1 - alpha^2)
// (n.x)^2)), x = l or v. Equal to G1(x) / (2 |n.x|) for the Smith G1 of GGX.
template <typename T>
T smithVisibilityFactor(T alpha, T cosNX, T cosHX) {
  if (!(cosHX > T(0))) return T(0);
  const T a2 = alpha * alpha;
  const T c = glm::abs(cosNX);
  return T(1) / (c + std::sqrt(a2 + (T(1) - a2) * c * c));
}

// V = G / (4 |n.l| |n.v|) with the separable G = G1(l) G1(v): the product of the two factors.
// h.l = h.v for the half vector, so one cosine serves both Heaviside steps.
template <typename T>
T smithJointVisibility(T alpha, T cosNL, T cosNV, T cosVH) {
  return smithVisibilityFactor(alpha, cosNL, cosVH) * smithVisibilityFactor(alpha, cosNV, cosVH);
}

// Schlick's weight (1 - |v.h|)^5.
template <typename T>
T schlickWeight(T cosVH) {
  const T m = T(1) - glm::abs(cosVH);
  const T m2 = m * m;
  return m2 * m2 * m;
}

// Schlick's Fresnel F = f0 + (1 - f0) (1 - |v.h|)^5, from the weight.
template <typename T>
T schlickFresnel(T f0, T weight) {
  return f0 + (T(1) - f0) * weight;
}
template <typename T>
Vec3T<T> schlickFresnel(const Vec3T<T>& f0, T weight) {
  return f0 + (Vec3T<T>(T(1)) - f0) * weight;
}

// diffuse_brdf(color) = (1 / pi) color: the Lambertian lobe.
template <typename T>
Vec3T<T> diffuseBrdf(const Vec3T<T>& color) {
  return color * (T(1) / glm::pi<T>());
}

// specular_brdf(alpha) = V D.
template <typename T>
T specularBrdf(T alpha, T cosNL, T cosNV, T cosNH, T sin2NH, T cosVH) {
  return smithJointVisibility(alpha, cosNL, cosNV, cosVH) * ggxDistribution(alpha, cosNH, sin2NH);
}

// dielectric_brdf = fresnel_mix(ior 1.5, base = diffuse_brdf(baseColor), layer = specular_brdf):
// mix(base, layer, F) with f0 = 0.04.
template <typename T>
Vec3T<T> dielectricBrdf(const Vec3T<T>& diffuse, T specular, T weight) {
  return glm::mix(diffuse, Vec3T<T>(specular), schlickFresnel(kDielectricF0<T>, weight));
}

// metal_brdf = conductor_fresnel(f0 = baseColor, specular_brdf): the specular lobe tinted by
// Schlick's Fresnel of the base colour.
template <typename T>
Vec3T<T> metalBrdf(const Vec3T<T>& baseColor, T specular, T weight) {
  return schlickFresnel(baseColor, weight) * specular;
}

// The material at one point, with its textures applied: what the BRDF needs besides cosines.
template <typename T>
struct MetallicRoughness {
  Vec3T<T> baseColor;
  T metallic;
  T alpha;  // ggxAlpha(roughness)
};

template <typename T>
MetallicRoughness<T> metallicRoughness(const Vec3T<T>& baseColor, T metallic, T roughness) {
  return {baseColor, metallic, ggxAlpha(roughness)};
}

// material = mix(dielectric_brdf, metal_brdf, metallic), the specification's complete model;
// zero where l is below the surface. A view below the shading normal (n.v < 0 near the
// silhouettes of smooth meshes) enters as |n.v|, as the specification writes it.
template <typename T>
Vec3T<T> metallicRoughnessBrdf(const MetallicRoughness<T>& m, T cosNL, T cosNV, T cosNH, T sin2NH,
                               T cosVH) {
  if (!(cosNL > T(0))) return Vec3T<T>(T(0));
  const T weight = schlickWeight(cosVH);
  const T specular = specularBrdf(m.alpha, cosNL, cosNV, cosNH, sin2NH, cosVH);
  return glm::mix(dielectricBrdf(diffuseBrdf(m.baseColor), specular, weight),
                  metalBrdf(m.baseColor, specular, weight), m.metallic);
}

// What the material reflects of a uniform environment of radiance 1, approximated by the split
// at normal incidence (weight 0): mix(0.04 + 0.96 baseColor, baseColor, metallic). The exact
// directional albedo depends on roughness and the view angle; this ignores both.
template <typename T>
Vec3T<T> metallicRoughnessAmbient(const MetallicRoughness<T>& m) {
  const Vec3T<T> dielectric = glm::mix(m.baseColor, Vec3T<T>(T(1)), kDielectricF0<T>);
  return glm::mix(dielectric, m.baseColor, m.metallic);
}

// v.h from unit l and v in any norm: |l + v|^2 = 2 + 2 l.v and v.(l + v) = 1 + l.v, so
// v.h = v.(l + v) / |l + v| = |l + v| / 2. Every space gets it from the length it already takes.
template <typename T>
T halfVectorCosine(T lengthOfLPlusV) {
  return lengthOfLPlusV * T(0.5);
}

// sin^2 of the angle between two unit vectors from the square c2 of their chord |a - b|:
// 1 - cos = c2 / 2, so sin^2 = (1 - cos)(1 + cos) = c2 (1 - c2 / 4). Near cos = 1 the chord's
// components carry the rounding of a and b (eps each, absolute), not that of 1 - cos: sin^2 is
// then good to ~eps / sin relative instead of eps / sin^2. Also right for a and b a few eps off
// unit length (their lengths' difference enters squared).
template <typename T>
T sineSquaredFromChord(T chordSquared) {
  return chordSquared * (T(1) - T(0.25) * chordSquared);
}

// sin^2 = (1 - cos)(1 + cos) from a cosine: relative error eps(T) / (1 - cos), for the spaces
// whose cosines are double (eps 1e-16: 2e-11 at sin^2 = 6e-6) and cannot form the chord.
template <typename T>
T sineSquaredFromCosine(T cosine) {
  return (T(1) - cosine) * (T(1) + cosine);
}

}  // namespace covariant
