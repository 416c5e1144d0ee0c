// The glTF metallic-roughness BRDF (brdf.h) against the specification's formulas, written here
// again from the vectors n, l, v (not from cosines), in double; its reciprocity; and each lobe's
// directional albedo, integrated over the hemisphere, against 1 (a white furnace).

#include <covariant/geometry/brdf.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>
#include <random>

namespace covariant {
namespace {

using glm::dvec3;

// The specification's Appendix B, literally: H = normalize(L + V); D with chi+(N.H); the
// separable Smith G = G1(L) G1(V) with G1(X) = 2 |N.X| chi+(H.X) / (|N.X| + sqrt(a^2 + (1 - a^2)
// (N.X)^2)); specular_brdf = G D / (4 |N.L| |N.V|); then its "full code" block.
dvec3 referenceBrdf(dvec3 n, dvec3 l, dvec3 v, dvec3 baseColor, double metallic, double roughness) {
  const double pi = glm::pi<double>();
  const double a = roughness * roughness, a2 = a * a;
  const dvec3 h = glm::normalize(l + v);
  const double nh = glm::dot(n, h), nl = glm::dot(n, l), nv = glm::dot(n, v);
  const double hl = glm::dot(h, l), hv = glm::dot(h, v);
  const auto chi = [](double x) { return x > 0.0 ? 1.0 : 0.0; };
  const double D = a2 * chi(nh) / (pi * std::pow(nh * nh * (a2 - 1.0) + 1.0, 2.0));
  const auto g1 = [&](double nx, double hx) {
    return 2.0 * std::abs(nx) * chi(hx) / (std::abs(nx) + std::sqrt(a2 + (1.0 - a2) * nx * nx));
  };
  const double G = g1(nl, hl) * g1(nv, hv);
  const double specular = D * G / (4.0 * std::abs(nv) * std::abs(nl));
  const double fresnelW = std::pow(1.0 - std::abs(glm::dot(v, h)), 5.0);
  const dvec3 diffuse = (1.0 / pi) * baseColor;
  const double dielectricFresnel = 0.04 + (1.0 - 0.04) * fresnelW;
  const dvec3 dielectric = diffuse * (1.0 - dielectricFresnel) + specular * dielectricFresnel;
  const dvec3 metal = (baseColor + (dvec3(1.0) - baseColor) * fresnelW) * specular;
  return dielectric * (1.0 - metallic) + metal * metallic;
}

// The implementation, fed the four cosines as a shading variant feeds them.
dvec3 implementedBrdf(dvec3 n, dvec3 l, dvec3 v, dvec3 baseColor, double metallic,
                      double roughness) {
  const MetallicRoughness<double> m = metallicRoughness(baseColor, metallic, roughness);
  const dvec3 h = glm::normalize(l + v);
  return metallicRoughnessBrdf(m, glm::dot(n, l), glm::dot(n, v), glm::dot(n, h),
                               sineSquaredFromCosine(glm::dot(n, h)),
                               halfVectorCosine(glm::length(l + v)));
}

dvec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  return glm::normalize(dvec3(normal(rng), normal(rng), normal(rng)));
}

// A direction of the upper hemisphere around +z at polar cosine c and azimuth phi.
dvec3 direction(double c, double phi) {
  const double s = std::sqrt(std::max(0.0, 1.0 - c * c));
  return {s * std::cos(phi), s * std::sin(phi), c};
}

TEST(MetallicRoughnessBrdf, EqualsTheSpecificationsFormulasAtSamplePoints) {
  std::mt19937_64 rng(26);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int compared = 0;
  for (int i = 0; i < 4000; ++i) {
    const dvec3 n = randomUnit(rng), l = randomUnit(rng), v = randomUnit(rng);
    if (!(glm::dot(n, l) > 1e-3) || !(glm::dot(n, v) > 1e-3)) continue;
    const dvec3 base(unit(rng), unit(rng), unit(rng));
    const double metallic = unit(rng), roughness = 0.05 + 0.95 * unit(rng);
    const dvec3 expected = referenceBrdf(n, l, v, base, metallic, roughness);
    const dvec3 got = implementedBrdf(n, l, v, base, metallic, roughness);
    for (int c = 0; c < 3; ++c)
      ASSERT_NEAR(got[c], expected[c], 1e-12 * std::max(1.0, expected[c]))
          << "sample " << i << " channel " << c;
    ++compared;
  }
  EXPECT_GT(compared, 800);
}

TEST(MetallicRoughnessBrdf, KnownValuesOfTheLobes) {
  // Normal incidence and reflection, l = v = n: D = 1 / (pi alpha^2), each visibility factor
  // 1 / (1 + 1) (sqrt(alpha^2 + 1 - alpha^2) = 1), Schlick weight 0.
  const double alpha = 0.25;
  EXPECT_NEAR(ggxDistribution(alpha, 1.0, 0.0), 1.0 / (glm::pi<double>() * alpha * alpha), 1e-12);
  EXPECT_NEAR(smithJointVisibility(alpha, 1.0, 1.0, 1.0), 0.25, 1e-15);
  EXPECT_EQ(schlickWeight(1.0), 0.0);
  EXPECT_EQ(schlickWeight(0.0), 1.0);
  EXPECT_EQ(ggxDistribution(alpha, -0.1, 0.99), 0.0) << "chi+(n.h)";
  EXPECT_EQ(smithVisibilityFactor(alpha, 0.5, 0.0), 0.0) << "chi+(h.x)";
  EXPECT_EQ(ggxAlpha(0.5), 0.25);
  EXPECT_EQ(ggxAlpha(0.0), kMinGgxAlpha<double>) << "alpha = 0 is never evaluated";
  // A metal has no diffuse lobe; a dielectric's f0 is 0.04.
  const MetallicRoughness<double> metal = metallicRoughness(dvec3(0.9, 0.6, 0.2), 1.0, 0.5);
  const double specular = specularBrdf(0.25, 1.0, 1.0, 1.0, 0.0, 1.0);
  EXPECT_NEAR(metallicRoughnessBrdf(metal, 1.0, 1.0, 1.0, 0.0, 1.0).y, 0.6 * specular, 1e-12);
  const MetallicRoughness<double> white = metallicRoughness(dvec3(1.0), 0.0, 0.5);
  EXPECT_NEAR(metallicRoughnessBrdf(white, 1.0, 1.0, 1.0, 0.0, 1.0).x,
              0.96 / glm::pi<double>() + 0.04 * specular, 1e-12);
  EXPECT_EQ(metallicRoughnessBrdf(white, -0.2, 1.0, 1.0, 0.0, 1.0), dvec3(0.0)) << "l below";
}

TEST(MetallicRoughnessBrdf, IsReciprocal) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const dvec3 n = randomUnit(rng), l = randomUnit(rng), v = randomUnit(rng);
    if (!(glm::dot(n, l) > 1e-3) || !(glm::dot(n, v) > 1e-3)) continue;
    const dvec3 base(unit(rng), unit(rng), unit(rng));
    const double metallic = unit(rng), roughness = unit(rng);
    const dvec3 forward = implementedBrdf(n, l, v, base, metallic, roughness);
    const dvec3 backward = implementedBrdf(n, v, l, base, metallic, roughness);
    for (int c = 0; c < 3; ++c)
      ASSERT_NEAR(forward[c], backward[c], 1e-12 * std::max(1.0, forward[c])) << "sample " << i;
  }
}

// The directional albedo of the specular lobe D V times fresnel(v.h), integral of f cos(n, l)
// over l, by the midpoint rule in the GGX half-vector parameterisation: tan^2(theta_h) = alpha^2
// u / (1 - u) puts equal D (n.h) dω_h mass in equal u, so the integral stays accurate however
// sharp the lobe; dω_l = 4 (v.h) dω_h.
template <typename Fresnel>
double weightedSpecularAlbedo(double alpha, double cosNV, int steps, const Fresnel& fresnel) {
  const dvec3 v = direction(cosNV, 0.0);
  double sum = 0.0;
  for (int i = 0; i < steps; ++i)
    for (int j = 0; j < steps; ++j) {
      const double u = (i + 0.5) / steps, phi = 2.0 * glm::pi<double>() * (j + 0.5) / steps;
      const double cosH = 1.0 / std::sqrt(1.0 + alpha * alpha * u / (1.0 - u));
      const dvec3 h = direction(cosH, phi);
      const double vh = glm::dot(v, h);
      const dvec3 l = 2.0 * vh * h - v;
      if (!(vh > 0.0) || !(l.z > 0.0)) continue;
      // Sample weight 1 / (D (n.h)) per unit of u and phi measure; f = F D V.
      sum += fresnel(vh) * smithJointVisibility(alpha, l.z, cosNV, vh) * l.z * 4.0 * vh / cosH;
    }
  return sum / (steps * steps);
}

// The specular lobe alone (Fresnel 1): also a white metal's whole BRDF.
double specularAlbedo(double alpha, double cosNV, int steps) {
  return weightedSpecularAlbedo(alpha, cosNV, steps, [](double) { return 1.0; });
}

// The directional albedo of the Fresnel-weighted diffuse lobe (1 - F) c / pi, c = 1, by
// cosine-weighted midpoints: l at cos = sqrt(u) makes the integral the mean of 1 - F.
double diffuseAlbedo(double cosNV, int steps) {
  const dvec3 v = direction(cosNV, 0.0);
  double sum = 0.0;
  for (int i = 0; i < steps; ++i)
    for (int j = 0; j < steps; ++j) {
      const dvec3 l =
          direction(std::sqrt((i + 0.5) / steps), 2.0 * glm::pi<double>() * (j + 0.5) / steps);
      sum += 1.0 - schlickFresnel(kDielectricF0<double>,
                                  schlickWeight(halfVectorCosine(glm::length(l + v))));
    }
  return sum / (steps * steps);
}

// The directional albedo of the specular lobe weighted by a white dielectric's Fresnel.
double dielectricSpecularAlbedo(double alpha, double cosNV, int steps) {
  return weightedSpecularAlbedo(alpha, cosNV, steps, [](double vh) {
    return schlickFresnel(kDielectricF0<double>, schlickWeight(vh));
  });
}

const double kRoughnesses[] = {0.0, 0.05, 0.1, 0.25, 0.5, 0.75, 1.0};
const double kViewCosines[] = {1.0, 0.9, 0.7, 0.5, 0.3, 0.1, 0.02};
constexpr int kSteps = 200;  // 200^2 midpoints per integral: ~1e-4 of the albedo

TEST(MetallicRoughnessBrdf, NoLobeReflectsMoreThanItReceives) {
  // The specular lobe alone, which is also a white metal's whole BRDF (Fresnel 1): at most 1 for
  // every roughness and view angle, and close to 1 when smooth and seen head-on (the Smith
  // masking then removes almost nothing).
  for (const double roughness : kRoughnesses)
    for (const double cosNV : kViewCosines) {
      const double a = specularAlbedo(ggxAlpha(roughness), cosNV, kSteps);
      EXPECT_LE(a, 1.0 + 1e-3) << "roughness " << roughness << ", n.v " << cosNV;
      EXPECT_GT(a, 0.3) << "roughness " << roughness << ", n.v " << cosNV;
    }
  EXPECT_GT(specularAlbedo(ggxAlpha(0.05), 1.0, kSteps), 0.99);
  // The diffuse lobe under the dielectric's Fresnel layer, white: below 1, by at least f0.
  for (const double cosNV : kViewCosines) {
    const double a = diffuseAlbedo(cosNV, kSteps);
    EXPECT_LE(a, 1.0 - kDielectricF0<double>) << "n.v " << cosNV;
    EXPECT_GT(a, 0.5) << "n.v " << cosNV;
  }
}

TEST(MetallicRoughnessBrdf, WhiteFurnaceOfTheWholeMaterial) {
  // A white material, mix(dielectric, metal, metallic): the metal part is the specular lobe
  // above (within 1), so the mix is within 1 wherever the dielectric is. The dielectric part adds
  // the diffuse and the Fresnel-weighted specular lobe. fresnel_mix weighs the diffuse lobe by 1 -
  // F(v.h) per light direction instead of by what the specular lobe leaves, which the
  // specification's own discussion says breaks energy conservation: towards grazing view both lobes
  // approach their maximum. Measured here: a white dielectric stays within 1 for n.v >= 0.9 at
  // every roughness, reaches about 1.03 at n.v = 0.5 and 1.84 at n.v = 0.02 (docs/design.md).
  double worst = 0.0;
  for (const double roughness : kRoughnesses)
    for (const double cosNV : kViewCosines) {
      const double alpha = ggxAlpha(roughness);
      const double dielectric =
          diffuseAlbedo(cosNV, kSteps) + dielectricSpecularAlbedo(alpha, cosNV, kSteps);
      if (cosNV >= 0.9) {
        EXPECT_LE(dielectric, 1.0) << "roughness " << roughness << ", n.v " << cosNV;
      }
      EXPECT_LT(dielectric, 1.9) << "roughness " << roughness << ", n.v " << cosNV;
      worst = std::max(worst, dielectric);
    }
  std::printf("worst white dielectric albedo: %.4f\n", worst);
}

}  // namespace
}  // namespace covariant
