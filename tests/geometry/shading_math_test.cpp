// Property tests of the cosine arithmetic of every shading space (shading_math.h): for seeded
// random matrices of every class, with and without mirror, and random normals, lights and view
// vectors, the modeling-space (Riemannian) and clipping-space forms reproduce the world cosine and
// the world phong term within bounds set by the conditioning of each form (1e-12 in double and
// 1e-5 in float for well-conditioned matrices); the Euclidean modeling-space form and the
// tangent-transformed normal do too for similarities, and do not otherwise.

#include <covariant/geometry/affine.h>
#include <covariant/geometry/brdf.h>
#include <covariant/geometry/normal_matrix.h>
#include <covariant/geometry/shading_math.h>
#include <covariant/geometry/transform_class.h>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "geometry/random_matrices.h"

namespace covariant {
namespace {

using test::describe;
using test::kAllMatrixKinds;
using test::MatrixKind;
using test::randomMatrix;
using test::randomUniform;
using test::randomUnitVector;
using test::seedTrace;
using test::testSeed;

constexpr int kMatrices = 200;       // per class and mirror flag
constexpr int kConfigurations = 20;  // normals, lights and views per matrix
constexpr double kShininess = 40.0;

// One random shading configuration, in double.
struct Configuration {
  glm::dmat3 A{1.0};
  glm::dvec3 t{0.0};
  Normal3d nObject{0.0, 1.0, 0.0};
  glm::dvec3 lWorld{0.0, 1.0, 0.0};  // unit, towards the light
  glm::dvec3 toEye{0.0, 0.0, 1.0};   // any length
};

// The camera of every configuration: a perspective like the renderer's (z_near 0.01), looking
// at the origin from ~10 units, so that the clip-space cancellation is as large as in a render.
glm::dmat4 clipFromWorld() {
  const glm::dmat4 view =
      glm::lookAt(glm::dvec3(1.0, 3.0, -9.0), glm::dvec3(0.0), glm::dvec3(0.0, 1.0, 0.0));
  return glm::perspective(glm::radians(40.0), 4.0 / 3.0, 0.01, 1000.0) * view;
}

template <typename T>
struct Cosines {
  T nl = 0, nh = 0;
  // The metallic-roughness BRDF's (brdf.h): n.v, and n.h, sin^2(n, h) and v.h from halfCosines.
  T nv = 0, nhOfPair = 0, sin2nh = 0, vh = 0;
};

// Every cosine a frame answers for the unit light vector l (in the frame's own norm).
template <typename T, typename Frame>
Cosines<T> cosinesOf(const Frame& frame, const Vec3T<T>& l) {
  Cosines<T> c{frame.cosine(l), frame.halfCosine(l), frame.viewCosine()};
  frame.halfCosines(l, c.nhOfPair, c.sin2nh, c.vh);
  return c;
}

double phong(double cosNH) {
  return std::pow(std::max(cosNH, 0.0), kShininess);
}

// The reference: eq. 14 with n_w = A^{-T} n_m, in double.
Cosines<double> world(const Configuration& c) {
  const EuclideanFrame<double> frame(mapNormal(inverseTranspose(c.A), c.nObject), c.toEye);
  return cosinesOf(frame, c.lWorld);
}

// `model`: l and v into modeling space with A^{-1}, every norm from G through its factor R (the
// variant's arithmetic: R, R^{-T} and the unit-in-G directional light precomputed in double, then
// rounded to T).
template <typename T>
Cosines<T> model(const Configuration& c) {
  const glm::dmat3 inverseA = glm::inverse(c.A);
  const glm::dmat3 R = metricFactor(c.A);
  glm::dvec3 l = inverseA * c.lWorld;
  l /= glm::length(R * l);
  const Mat3T<T> factor(R), inverseFactorT(glm::transpose(glm::inverse(R)));
  const RiemannianFrame<T> frame(factor, inverseFactorT, Normal3<T>(c.nObject),
                                 Vec3T<T>(inverseA * c.toEye));
  return cosinesOf(frame, Vec3T<T>(l));
}

// `model-euclidean`: the same vectors, Euclidean norms.
template <typename T>
Cosines<T> modelEuclidean(const Configuration& c) {
  const glm::dmat3 inverseA = glm::inverse(c.A);
  const Vec3T<T> l(glm::normalize(inverseA * c.lWorld));
  const EuclideanFrame<T> frame(Normal3<T>(c.nObject), Vec3T<T>(inverseA * c.toEye));
  return cosinesOf(frame, l);
}

// `tangent`: n_w = A n_m.
template <typename T>
Cosines<T> tangent(const Configuration& c) {
  const EuclideanFrame<T> frame(mapLikeTangent(Mat3T<T>(c.A), Normal3<T>(c.nObject)),
                                Vec3T<T>(c.toEye));
  return cosinesOf(frame, Vec3T<T>(c.lWorld));
}

// `clip`: Q^{-T} (n, 0) . C V (l, 0), world norms.
template <typename T>
Cosines<T> clip(const Configuration& c) {
  const glm::dmat4 cv = clipFromWorld();
  const Affine m{c.A, c.t};
  const Mat3x4T<T> normalClip(normalClipFromObject(cv, m.toMat4()));
  const Mat3x4T<T> clipDirections((Mat3x4T<double>(cv)));
  const ClipFrame<T> frame(normalClip, clipDirections, Normal3<T>(c.nObject),
                           Normal3<T>(mapNormal(inverseTranspose(c.A), c.nObject)),
                           Vec3T<T>(c.toEye));
  return cosinesOf(frame, Vec3T<T>(c.lWorld));
}

Configuration randomConfiguration(std::mt19937_64& rng, const glm::dmat3& A) {
  Configuration c;
  c.A = A;
  c.t = {randomUniform(rng, -4.0, 4.0), randomUniform(rng, -2.0, 2.0),
         randomUniform(rng, -4.0, 4.0)};
  c.nObject = Normal3d(randomUnitVector(rng));
  c.lWorld = randomUnitVector(rng);
  // The half vector is undefined where the light is exactly behind the viewer; stay clear.
  do c.toEye = randomUnitVector(rng) * randomUniform(rng, 0.5, 12.0);
  while (glm::length(c.lWorld + glm::normalize(c.toEye)) < 0.1);
  return c;
}

// Runs `body(configuration)` over every class, mirror flag, matrix and configuration, with the
// seed, class and matrix traced.
template <typename Body>
void forEveryConfiguration(Body body) {
  const std::uint64_t seed = testSeed();
  SCOPED_TRACE(seedTrace(seed));
  std::mt19937_64 rng(seed);
  for (MatrixKind kind : kAllMatrixKinds)
    for (bool mirror : {false, true}) {
      SCOPED_TRACE(test::describe(kind, mirror));
      for (int i = 0; i < kMatrices; ++i) {
        const glm::dmat3 A = randomMatrix(rng, kind, mirror);
        SCOPED_TRACE(describe(A));
        for (int j = 0; j < kConfigurations; ++j) body(kind, randomConfiguration(rng, A));
        if (::testing::Test::HasFailure()) return;
      }
    }
}

// Rounding bounds, from the conditioning of each form (cond: the 2-norm condition number of A;
// h: |l + v| of the unit world vectors, which the half vector divides by):
//  - world: ~eps cond (A^{-T} n);
//  - model: ~eps cond, lengths through the factor R of G = R^T R (G itself, formed in the
//    precision T, squared the condition number: eps cond^2);
//  - clip: ~eps cond d / (2 z_near): under the perspective the 4-component dot product cancels
//    two terms ~d / (2 z_near) = 10 / 0.02 = 500 times larger than the result (which is why the
//    clip variant computes in double).
// The constants are about 3 times the worst ratio measured with the default seed, so for
// cond(A) <= 10 the bounds are about 1e-12 (double) and 1e-5 (float).
template <typename T>
double modelBound(const Configuration& c, bool half) {
  const double eps = std::numeric_limits<T>::epsilon(), k = conditionNumber(c.A);
  return 16.0 * eps * k / (half ? glm::length(c.lWorld + glm::normalize(c.toEye)) : 1.0);
}
double clipBound(const Configuration& c, bool half) {
  const double eps = std::numeric_limits<double>::epsilon(), k = conditionNumber(c.A);
  return 8192.0 * eps * k / (half ? glm::length(c.lWorld + glm::normalize(c.toEye)) : 1.0);
}

TEST(ShadingMath, ModelAndClipReproduceTheWorldCosineInDouble) {
  forEveryConfiguration([](MatrixKind, const Configuration& c) {
    const Cosines<double> reference = world(c);
    const Cosines<double> m = model<double>(c), q = clip<double>(c);
    EXPECT_NEAR(m.nl, reference.nl, modelBound<double>(c, false));
    EXPECT_NEAR(m.nh, reference.nh, modelBound<double>(c, true));
    EXPECT_NEAR(phong(m.nh), phong(reference.nh), kShininess * modelBound<double>(c, true));
    EXPECT_NEAR(q.nl, reference.nl, clipBound(c, false));
    EXPECT_NEAR(q.nh, reference.nh, clipBound(c, true));
    EXPECT_NEAR(phong(q.nh), phong(reference.nh), kShininess * clipBound(c, true));
  });
}

TEST(ShadingMath, ModelReproducesTheWorldCosineInFloat) {
  // The variants' own precision: float inputs rounded from the double matrices, as the
  // constructors do. (`clip` is not run in float: see clipBound.)
  forEveryConfiguration([](MatrixKind, const Configuration& c) {
    const Cosines<double> reference = world(c);
    const Cosines<float> m = model<float>(c);
    EXPECT_NEAR(double(m.nl), reference.nl, modelBound<float>(c, false));
    EXPECT_NEAR(double(m.nh), reference.nh, modelBound<float>(c, true));
    EXPECT_NEAR(phong(double(m.nh)), phong(reference.nh), kShininess * modelBound<float>(c, true));
  });
}

TEST(ShadingMath, TheMetricFactorIsTheCholeskyFactorOfTheMetric) {
  forEveryConfiguration([](MatrixKind, const Configuration& c) {
    const glm::dmat3 R = metricFactor(c.A), G = firstFundamentalMatrix(c.A);
    EXPECT_EQ(R[0][1], 0.0);  // upper triangular (column-major: R[column][row])
    EXPECT_EQ(R[0][2], 0.0);
    EXPECT_EQ(R[1][2], 0.0);
    for (int i = 0; i < 3; ++i) EXPECT_GT(R[i][i], 0.0);
    const glm::dmat3 RtR = glm::transpose(R) * R;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(RtR[i][j], G[i][j], 1e-12 * (G[i][i] + G[j][j]));
  });
}

// Up to cond 1e8 (ten times the loader's limit) the factor keeps a length to ~eps cond: an
// object-space vector along A's thin direction (where v^T G v cancels most) gets its world length
// to 1e-7 in double, where G = A^T A, formed in double, is off by eps cond^2 ~ 1.
TEST(ShadingMath, TheMetricFactorKeepsLengthsUpToTheLoadersConditionNumber) {
  for (const double c : {1e2, 1e4, 1e6, 1e8}) {
    SCOPED_TRACE(c);
    const glm::dmat3 turn = rotation({0.3, 1.0, -0.2}, 37.0).A;
    const glm::dmat3 A = glm::transpose(turn) *
                         glm::dmat3(glm::dvec3(1.0, 0.0, 0.0), glm::dvec3(0.0, 1.0 / c, 0.0),
                                    glm::dvec3(0.0, 0.0, 0.5)) *
                         rotation({-0.7, 0.2, 1.0}, 61.0).A;
    const glm::dvec3 world = glm::normalize(glm::dvec3(0.2, 1.0, 0.4));  // unit, mostly thin
    const glm::dvec3 v = glm::inverse(A) * world;
    const glm::dmat3 R = metricFactor(A);
    EXPECT_NEAR(glm::length(R * v), 1.0, 16.0 * std::numeric_limits<double>::epsilon() * c);
    const glm::dvec3 n = glm::transpose(A) * world;  // a covector whose world length is 1
    EXPECT_NEAR(glm::length(glm::transpose(glm::inverse(R)) * n), 1.0,
                16.0 * std::numeric_limits<double>::epsilon() * c);
    if (c >= 1e8) {  // the metric itself has lost every digit there
      const double squared = metricLengthSquared(firstFundamentalMatrix(A), v);
      EXPECT_FALSE(std::abs(squared - 1.0) < 1e-3) << squared;
    }
  }
}

TEST(ShadingMath, WellConditionedMatricesMeetTheFixedBounds) {
  // The scenes' matrices have cond(A) <= ~4: there, 1e-12 in double and 1e-5 in float hold.
  const std::uint64_t seed = testSeed();
  SCOPED_TRACE(seedTrace(seed));
  std::mt19937_64 rng(seed);
  int checked = 0;
  for (int i = 0; i < kMatrices * 4; ++i) {
    const glm::dmat3 A = randomMatrix(rng, kAllMatrixKinds[i % 4], i % 8 >= 4);
    if (conditionNumber(A) > 4.0) continue;
    ++checked;
    SCOPED_TRACE(describe(A));
    for (int j = 0; j < kConfigurations; ++j) {
      Configuration c = randomConfiguration(rng, A);
      if (glm::length(c.lWorld + glm::normalize(c.toEye)) < 0.5) continue;
      const Cosines<double> reference = world(c);
      const Cosines<double> md = model<double>(c);
      const Cosines<float> mf = model<float>(c);
      EXPECT_NEAR(md.nl, reference.nl, 1e-12);
      EXPECT_NEAR(md.nh, reference.nh, 1e-12);
      EXPECT_NEAR(double(mf.nl), reference.nl, 1e-5);
      EXPECT_NEAR(double(mf.nh), reference.nh, 1e-5);
    }
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(checked, kMatrices * 2);  // rigid and similarity always qualify
}

TEST(ShadingMath, NaiveVariantsAgreeForSimilaritiesOnly) {
  const std::uint64_t seed = testSeed();
  SCOPED_TRACE(seedTrace(seed));
  std::mt19937_64 rng(seed);
  for (MatrixKind kind : kAllMatrixKinds)
    for (bool mirror : {false, true}) {
      SCOPED_TRACE(test::describe(kind, mirror));
      const bool similarity = kind == MatrixKind::kRigid || kind == MatrixKind::kSimilarity;
      for (int i = 0; i < kMatrices; ++i) {
        const glm::dmat3 A = randomMatrix(rng, kind, mirror);
        SCOPED_TRACE(describe(A));
        double worstEuclidean = 0.0, worstTangent = 0.0;
        for (int j = 0; j < kConfigurations; ++j) {
          const Configuration c = randomConfiguration(rng, A);
          const Cosines<double> reference = world(c);
          const Cosines<double> e = modelEuclidean<double>(c), g = tangent<double>(c);
          worstEuclidean = std::max(
              {worstEuclidean, std::abs(e.nl - reference.nl), std::abs(e.nh - reference.nh)});
          worstTangent = std::max(
              {worstTangent, std::abs(g.nl - reference.nl), std::abs(g.nh - reference.nh)});
        }
        if (similarity) {
          EXPECT_LT(worstEuclidean, 1e-12);
          EXPECT_LT(worstTangent, 1e-12);
        } else {
          // Anisotropic (cond >= 2) and shear matrices: some of 20 random configurations
          // must show the error clearly.
          EXPECT_GT(worstEuclidean, 1e-3);
          EXPECT_GT(worstTangent, 1e-3);
        }
        if (::testing::Test::HasFailure()) return;
      }
    }
}

TEST(ShadingMath, TheMetricGivesWorldLengthsAndDistances) {
  forEveryConfiguration([](MatrixKind, const Configuration& c) {
    const glm::dmat3 inverseA = glm::inverse(c.A);
    const glm::dmat3 G = firstFundamentalMatrix(c.A);
    const glm::dmat3 inverseG = inverseA * glm::transpose(inverseA);
    // A point-light offset: d_m^T G d_m = |d_w|^2.
    const glm::dvec3 pObject = c.nObject.asVector() * 0.7 + glm::dvec3(0.1, -0.2, 0.3);
    const glm::dvec3 light = c.toEye * 1.3 + glm::dvec3(0.5, 2.0, -1.0);
    const glm::dvec3 dWorld = light - (c.A * pObject + c.t);
    const glm::dvec3 dModel = inverseA * (light - c.t) - pObject;
    EXPECT_NEAR(metricLengthSquared(G, dModel), glm::dot(dWorld, dWorld),
                1e-12 * glm::dot(dWorld, dWorld));
    // A normal: n_m^T G^{-1} n_m = |A^{-T} n_m|^2.
    const Normal3d nWorld = mapNormal(inverseTranspose(c.A), c.nObject);
    EXPECT_NEAR(metricLengthSquared(inverseG, c.nObject.asVector()), lengthSquared(nWorld),
                1e-12 * lengthSquared(nWorld));
  });
}

// The metallic-roughness BRDF (brdf.h) at one configuration from a space's cosines: base colour,
// metallic and roughness fixed, so that the lobe is sharp enough to magnify cosine errors.
double brdfOf(const Cosines<double>& c) {
  const MetallicRoughness<double> m = metallicRoughness(glm::dvec3(0.9, 0.6, 0.3), 0.5, 0.3);
  return metallicRoughnessBrdf(m, c.nl, c.nv, c.nhOfPair, c.sin2nh, c.vh).y * std::max(c.nl, 0.0);
}

TEST(ShadingMath, ModelAndClipReproduceTheBrdfsCosinesInDouble) {
  // n.v and v.h = |l + v| / 2 in each space's own norm, and the GGX BRDF times cos(n, l) they
  // give; the BRDF's derivative in n.h is ~2 D / (alpha^2) times larger than phong's, hence its
  // bound's factor.
  forEveryConfiguration([](MatrixKind, const Configuration& c) {
    const Cosines<double> reference = world(c);
    const Normal3d nWorld = normalize(mapNormal(inverseTranspose(c.A), c.nObject));
    const glm::dvec3 v = glm::normalize(c.toEye);
    EXPECT_NEAR(reference.nv, dot(nWorld, v), 1e-12);
    EXPECT_NEAR(reference.vh, glm::dot(v, glm::normalize(c.lWorld + v)), 1e-12);
    EXPECT_NEAR(reference.nhOfPair, reference.nh, 1e-12);
    for (const Cosines<double>& space : {model<double>(c), clip<double>(c)}) {
      const double bound = std::max(modelBound<double>(c, true), clipBound(c, true));
      EXPECT_NEAR(space.nv, reference.nv, bound);
      EXPECT_NEAR(space.nhOfPair, reference.nh, bound);
      EXPECT_NEAR(space.vh, reference.vh, bound);
      EXPECT_NEAR(brdfOf(space), brdfOf(reference), 1e3 * bound * std::max(1.0, brdfOf(reference)));
    }
  });
}

// The GGX peak of a near-mirror (roughness 0.05 and the clamp's 0.032: alpha 0.0025 and 1e-3),
// evaluated in float from the world frame's cosines, as `world` evaluates it: D from the frame's
// sin^2(n, h) (the chord |n - h|) stays near D in double from the same float vectors
// over the lobe (half angles up to 3 alpha) to 16 eps 2 / alpha, where D from 1 - cos^2 of the
// float cosine (what ggxDistribution took before) is off by percents.
TEST(ShadingMath, TheFloatWorldFrameResolvesTheGgxPeakOfANearMirror) {
  std::mt19937_64 rng(testSeed() + 7);
  for (const float alpha : {0.0025f, 0.001f}) {
    double worst = 0.0, worstOfCosine = 0.0;
    for (int i = 0; i < 2000; ++i) {
      const glm::dvec3 n = randomUnitVector(rng), v0 = randomUnitVector(rng);
      const glm::dvec3 v = glm::dot(n, v0) > 0.0 ? v0 : -v0;
      // A half vector at angle theta from n, and l the mirror of v about it.
      const glm::dvec3 side = glm::normalize(glm::cross(n, randomUnitVector(rng)));
      const double theta = randomUniform(rng, 0.0, 3.0 * alpha);
      const glm::dvec3 h = std::cos(theta) * n + std::sin(theta) * side;
      const glm::dvec3 l = 2.0 * glm::dot(v, h) * h - v;
      if (!(glm::dot(n, l) > 0.05) || !(glm::dot(n, v) > 0.05)) continue;
      const glm::vec3 nf(n), vf(v), lf(l);
      float cosNH, sin2NH, cosVH;
      EuclideanFrame<float>(Normal3f(nf), vf).halfCosines(lf, cosNH, sin2NH, cosVH);
      // The reference from the same float vectors, in double: sin^2 from the cross product.
      const glm::dvec3 nd = glm::normalize(glm::dvec3(nf)), vd = glm::normalize(glm::dvec3(vf));
      const glm::dvec3 hd = glm::normalize(glm::normalize(glm::dvec3(lf)) + vd);
      const glm::dvec3 cross = glm::cross(nd, hd);
      const double exact = ggxDistribution(double(alpha), glm::dot(nd, hd), glm::dot(cross, cross));
      const auto relative = [&](float d) { return std::abs(double(d) / exact - 1.0); };
      worst = std::max(worst, relative(ggxDistribution(alpha, cosNH, sin2NH)));
      worstOfCosine = std::max(
          worstOfCosine, relative(ggxDistribution(alpha, cosNH, sineSquaredFromCosine(cosNH))));
    }
    // d ln D / d theta is at most 2 / alpha (at theta ~ alpha): a few eps of angle, magnified.
    const double bound = 16.0 * std::numeric_limits<float>::epsilon() * 2.0 / alpha;
    EXPECT_LT(worst, bound) << "alpha " << alpha;
    EXPECT_GT(worstOfCosine, 10.0 * bound)
        << "alpha " << alpha << ": the cancellation the chord avoids";
    std::printf("alpha %g: worst relative error of D %.3g (bound %.3g), from 1 - cos^2 %.3g\n",
                alpha, worst, bound, worstOfCosine);
  }
}

}  // namespace
}  // namespace covariant
