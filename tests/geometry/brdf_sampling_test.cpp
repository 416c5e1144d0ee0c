// BRDF sampling (brdf_sampling.h) and emitter sampling (light_sampling.h), in double: each pdf
// integrates to 1 over the sphere (midpoint quadrature), the sampled directions have the moments
// the pdf gives them, and the estimator f cos / pdf of a BRDF's albedo equals its quadrature.

#include <covariant/geometry/brdf_sampling.h>
#include <covariant/geometry/light_sampling.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>
#include <random>

namespace covariant {
namespace {

using glm::dvec2;
using glm::dvec3;

const dvec3 kNormal(0.0, 0.0, 1.0);

dvec3 viewAt(double cosTheta) {
  return dvec3(std::sqrt(1.0 - cosTheta * cosTheta), 0.0, cosTheta);
}

// The integral of g over the unit sphere by the midpoint rule in (cos theta, phi).
double sphereIntegral(const std::function<double(const dvec3&)>& g, int n = 500) {
  const double pi = glm::pi<double>();
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double c = -1.0 + 2.0 * (i + 0.5) / n, s = std::sqrt(1.0 - c * c);
    for (int j = 0; j < 2 * n; ++j) {
      const double phi = 2.0 * pi * (j + 0.5) / (2 * n);
      sum += g(dvec3(s * std::cos(phi), s * std::sin(phi), c));
    }
  }
  return sum * (2.0 / n) * (2.0 * pi / (2 * n));
}

// The cosines of l and v about +z: n.l, n.v, n.h, sin^2(n, h), v.h, as a shading variant
// computes them.
struct Cosines {
  double nl, nv, nh, sin2nh, vh;
};
Cosines cosines(const dvec3& l, const dvec3& v) {
  const dvec3 h = l + v;
  const double length = glm::length(h);
  return {l.z, v.z, h.z / length, sineSquaredFromCosine(h.z / length), halfVectorCosine(length)};
}

// One lobe: a sampler of world directions (zero: no sample) and its pdf.
struct Lobe {
  std::function<dvec3(const dvec3& v, dvec2 u)> sample;
  std::function<double(const dvec3& l, const dvec3& v)> pdf;
};

Lobe cosineLobe() {
  return {[](const dvec3&, dvec2 u) { return cosineHemisphereDirection(u); },
          [](const dvec3& l, const dvec3&) { return cosineHemispherePdf(l.z); }};
}
Lobe ggxLobe(double alpha) {
  return {
      [alpha](const dvec3& v, dvec2 u) { return reflectAbout(v, ggxVisibleNormal(alpha, v, u)); },
      [alpha](const dvec3& l, const dvec3& v) {
        const Cosines c = cosines(l, v);
        return ggxVisibleNormalPdf(alpha, c.nv, c.nh, c.sin2nh, c.vh);
      }};
}
Lobe phongLobe(double shininess) {
  return {[shininess](const dvec3& v, dvec2 u) {
            const dvec3 h = blinnPhongHalfVector(shininess, u);
            return glm::dot(v, h) > 0.0 ? reflectAbout(v, h) : dvec3(0.0);
          },
          [shininess](const dvec3& l, const dvec3& v) {
            const Cosines c = cosines(l, v);
            return blinnPhongPdf(shininess, c.nh, c.vh);
          }};
}

TEST(BrdfSampling, EachPdfIntegratesToOneOverTheSphere) {
  for (double cv : {1.0, 0.7, 0.2}) {
    const dvec3 v = viewAt(cv);
    const auto integral = [&](const Lobe& lobe) {
      return sphereIntegral([&](const dvec3& l) { return lobe.pdf(l, v); });
    };
    EXPECT_NEAR(integral(cosineLobe()), 1.0, 1e-4) << cv;
    for (double alpha : {1.0, 0.5, 0.25}) EXPECT_NEAR(integral(ggxLobe(alpha)), 1.0, 2e-3) << cv;
  }
  // The Blinn-Phong half vectors with v.h <= 0 make no sample: seen along n there are none.
  EXPECT_NEAR(sphereIntegral([](const dvec3& l) { return phongLobe(20.0).pdf(l, kNormal); }), 1.0,
              2e-3);
}

// E[g(l)] over the lobe's samples against the quadrature of g pdf, for moments g of the
// direction, within 5 standard errors; and the share of directions that are samples at all.
void expectMomentsMatch(const Lobe& lobe, const dvec3& v) {
  const std::function<double(const dvec3&)> moments[] = {
      [](const dvec3& l) { return l.x; }, [](const dvec3& l) { return l.z; },
      [](const dvec3& l) { return l.z * l.z; }, [](const dvec3& l) { return l.x * l.z; }};
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> uniform;
  constexpr int kSamples = 50000;
  std::vector<dvec3> samples;
  for (int i = 0; i < kSamples; ++i) {
    const dvec3 l = lobe.sample(v, dvec2(uniform(rng), uniform(rng)));
    if (glm::dot(l, l) > 0.0) samples.push_back(l);
  }
  const double accepted = static_cast<double>(samples.size()) / kSamples;
  EXPECT_NEAR(accepted, sphereIntegral([&](const dvec3& l) { return lobe.pdf(l, v); }), 5e-3);
  for (const auto& g : moments) {
    double sum = 0.0, sum2 = 0.0;
    for (const dvec3& l : samples) {
      sum += g(l);
      sum2 += g(l) * g(l);
    }
    const double count = static_cast<double>(samples.size());
    const double mean = sum / count;
    const double error = std::sqrt((sum2 / count - mean * mean) / count);
    const double expected =
        sphereIntegral([&](const dvec3& l) { return g(l) * lobe.pdf(l, v); }) / accepted;
    EXPECT_NEAR(mean, expected, 5.0 * error + 1e-3);
  }
}

TEST(BrdfSampling, SampledDirectionsFollowThePdf) {
  for (double cv : {0.9, 0.4}) {
    expectMomentsMatch(cosineLobe(), viewAt(cv));
    expectMomentsMatch(ggxLobe(0.5), viewAt(cv));
    expectMomentsMatch(ggxLobe(0.25), viewAt(cv));
    expectMomentsMatch(phongLobe(10.0), viewAt(cv));
  }
}

// The metallic-roughness material sampled as the renderer does: the specular lobe with
// metallicRoughnessSpecularProbability, else the cosine lobe, weighted by the mixture's pdf.
TEST(BrdfSampling, EstimatorOfTheAlbedoEqualsItsQuadrature) {
  for (const dvec3 base : {dvec3(0.8, 0.5, 0.2), dvec3(0.9)})
    for (double metallic : {0.0, 0.5, 1.0})
      for (double roughness : {0.4, 0.8}) {
        const MetallicRoughness<double> m = metallicRoughness(base, metallic, roughness);
        const dvec3 v = viewAt(0.6);
        const auto fcos = [&](const dvec3& l) {
          const Cosines c = cosines(l, v);
          return metallicRoughnessBrdf(m, c.nl, c.nv, c.nh, c.sin2nh, c.vh).g * std::max(0.0, c.nl);
        };
        const double p = metallicRoughnessSpecularProbability(m);
        const Lobe specular = ggxLobe(m.alpha), diffuse = cosineLobe();
        const auto pdf = [&](const dvec3& l) {
          return lobeMixturePdf(p, specular.pdf(l, v), diffuse.pdf(l, v));
        };
        std::mt19937_64 rng(5);
        std::uniform_real_distribution<double> uniform;
        constexpr int kSamples = 40000;
        double sum = 0.0, sum2 = 0.0;
        for (int i = 0; i < kSamples; ++i) {
          const dvec2 u(uniform(rng), uniform(rng));
          const dvec3 l = uniform(rng) < p ? specular.sample(v, u) : diffuse.sample(v, u);
          const double x = pdf(l) > 0.0 ? fcos(l) / pdf(l) : 0.0;
          sum += x;
          sum2 += x * x;
        }
        const double mean = sum / kSamples;
        const double error = std::sqrt((sum2 / kSamples - mean * mean) / kSamples);
        EXPECT_NEAR(mean, sphereIntegral(fcos), 5.0 * error + 1e-3) << metallic << " " << roughness;
      }
}

TEST(BrdfSampling, PhongEstimatorEqualsItsQuadrature) {
  const double shininess = 30.0, albedo = 0.5, specular = 0.4;
  const dvec3 v = viewAt(0.8);
  const auto fcos = [&](const dvec3& l) {  // lighting.h's reflectance over pi
    const Cosines c = cosines(l, v);
    if (!(c.nl > 0.0)) return 0.0;
    return (albedo + (c.nh > 0.0 ? specular * std::pow(c.nh, shininess) : 0.0)) * c.nl /
           glm::pi<double>();
  };
  const double p = specularLobeProbability(specular, albedo);
  const Lobe lobes[] = {phongLobe(shininess), cosineLobe()};
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> uniform;
  constexpr int kSamples = 100000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const dvec2 u(uniform(rng), uniform(rng));
    const dvec3 l = lobes[uniform(rng) < p ? 0 : 1].sample(v, u);
    if (!(glm::dot(l, l) > 0.0)) continue;
    const double pdf = lobeMixturePdf(p, lobes[0].pdf(l, v), lobes[1].pdf(l, v));
    const double x = pdf > 0.0 ? fcos(l) / pdf : 0.0;
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / kSamples;
  const double error = std::sqrt((sum2 / kSamples - mean * mean) / kSamples);
  EXPECT_NEAR(mean, sphereIntegral(fcos), 5.0 * error + 1e-3);
}

TEST(BrdfSampling, OrthonormalBasisIsOrthonormalAndRightHanded) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 1000; ++i) {
    const dvec3 n = glm::normalize(dvec3(normal(rng), normal(rng), normal(rng)));
    dvec3 t, b;
    orthonormalBasis(n, t, b);
    EXPECT_NEAR(glm::dot(t, t), 1.0, 1e-12);
    EXPECT_NEAR(glm::dot(b, b), 1.0, 1e-12);
    EXPECT_NEAR(glm::dot(t, n), 0.0, 1e-12);
    EXPECT_NEAR(glm::dot(b, n), 0.0, 1e-12);
    EXPECT_NEAR(glm::dot(glm::cross(t, b), n), 1.0, 1e-12);
  }
}

TEST(BrdfSampling, PowerHeuristicWeightsSumToOne) {
  EXPECT_DOUBLE_EQ(powerHeuristic(2.0, 1.0) + powerHeuristic(1.0, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(powerHeuristic(2.0, 1.0), 0.8);
  EXPECT_EQ(powerHeuristic(0.0, 0.0), 0.0);
}

// Uniform by area: the mean of the sampled points is the centroid, and the second moment that of
// the triangle (the mean of the vertices' pairwise products).
TEST(LightSampling, TrianglePointsAreUniformByArea) {
  const dvec3 p0(0.0), p1(3.0, 0.0, 0.0), p2(1.0, 2.0, 0.0);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uniform;
  constexpr int kSamples = 200000;
  dvec3 mean(0.0);
  double xx = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const dvec2 b = uniformTriangleBarycentrics(dvec2(uniform(rng), uniform(rng)));
    ASSERT_GE(b.x, 0.0);
    ASSERT_GE(b.y, 0.0);
    ASSERT_LE(b.x + b.y, 1.0 + 1e-12);
    const dvec3 p = (1.0 - b.x - b.y) * p0 + b.x * p1 + b.y * p2;
    mean += p / double(kSamples);
    xx += p.x * p.x / kSamples;
  }
  const dvec3 centroid = (p0 + p1 + p2) / 3.0;
  EXPECT_NEAR(mean.x, centroid.x, 0.01);
  EXPECT_NEAR(mean.y, centroid.y, 0.01);
  // E[x^2] over a triangle = (sum x_i^2 + sum_{i<j} x_i x_j) / 6.
  const double expected = (9.0 + 1.0 + 3.0) / 6.0;
  EXPECT_NEAR(xx, expected, 0.02);
  EXPECT_DOUBLE_EQ(triangleArea(p0, p1, p2), 3.0);
}

TEST(LightSampling, SolidAnglePdfIsTheChangeOfMeasure) {
  EXPECT_DOUBLE_EQ(solidAnglePdf(0.5, 4.0, 0.5), 4.0);
  EXPECT_DOUBLE_EQ(solidAnglePdf(0.5, 4.0, -0.5), 4.0);  // emitters emit from both sides
  EXPECT_EQ(solidAnglePdf(0.5, 4.0, 0.0), 0.0);
}

}  // namespace
}  // namespace covariant
