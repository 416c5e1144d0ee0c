// Property tests of the sampling frame (sampling_frame.h): the world frame is Duff's orthonormal
// right-handed basis, with its seam away from common normals; for seeded random matrices of every
// class, with and without mirror, and ill-conditioned ones up to cond 1e5, the frame built in
// modeling space with the metric maps by A onto the world frame, and the frame built in clipping
// space by (C V)^{-1}, within a bound of eps cond; a view vector has the same local coordinates in
// each, and so a BRDF sample drawn from the same random numbers (cosine, GGX visible normals,
// Blinn-Phong) is the same world direction.

#include <covariant/geometry/brdf_sampling.h>
#include <covariant/geometry/normal_matrix.h>
#include <covariant/geometry/sampling_frame.h>
#include <covariant/geometry/shading_math.h>
#include <covariant/geometry/transform_class.h>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "geometry/random_matrices.h"

namespace covariant {
namespace {

using test::describe;
using test::randomRotation;
using test::randomUniform;
using test::randomUnitVector;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr int kMatrices = 100;  // per class and mirror flag
constexpr int kNormals = 10;    // per matrix

// A (C V) as the renderer's camera makes it: perspective, z_near 0.01, ~10 units from the origin.
glm::dmat4 clipFromWorld() {
  const glm::dmat4 view =
      glm::lookAt(glm::dvec3(1.0, 3.0, -9.0), glm::dvec3(0.0), glm::dvec3(0.0, 1.0, 0.0));
  return glm::perspective(glm::radians(40.0), 4.0 / 3.0, 0.01, 1000.0) * view;
}

double maxDifference(const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 d = glm::abs(a - b);
  return std::max(d.x, std::max(d.y, d.z));
}

// The frame is as exact as the A^{-1} it is given (glm::inverse, as ModelShading takes it): eps
// cond(A), plus the residual max |A A^{-1} - I| of that inverse, which for cofactors reaches
// ~600 eps cond at cond 1e5.
double inverseError(const glm::dmat3& A) {
  const glm::dmat3 residual = A * glm::inverse(A) - glm::dmat3(1.0);
  return kEps * conditionNumber(A) + test::maxAbs(residual);
}

// R1 diag(1, cond^u, cond) R2 / cond^(1/2), optionally mirrored: condition number `cond`.
glm::dmat3 illConditioned(std::mt19937_64& rng, double cond, bool mirror) {
  glm::dmat3 D(1.0);
  D[1][1] = std::pow(cond, randomUniform(rng, 0.0, 1.0));
  D[2][2] = cond;
  if (mirror) D[0][0] = -1.0;
  return randomRotation(rng) * D * randomRotation(rng) / std::sqrt(cond);
}

// Runs body(A) for random matrices of every class and mirror flag, then for ill-conditioned ones.
template <typename Body>
void forEveryMatrix(Body body) {
  test::forEveryMatrixClass(kMatrices,
                            [&](const glm::dmat3& A, test::MatrixKind, auto&) { body(A); });
  std::mt19937_64 rng(test::testSeed() + 1);
  for (const double cond : {1e2, 1e3, 1e4, 1e5})
    for (const bool mirror : {false, true})
      for (int i = 0; i < kMatrices / 4; ++i) {
        const glm::dmat3 A = illConditioned(rng, cond, mirror);
        SCOPED_TRACE(describe(A));
        body(A);
        if (::testing::Test::HasFailure()) return;
      }
}

// A random normal covector of modeling space and the unit world normal it maps to (eq. 9), away
// from the frame's seam by more than `seam` (where rounding may take the other sign).
struct NormalPair {
  Normal3d model;
  glm::dvec3 world;
};
NormalPair randomNormal(std::mt19937_64& rng, const glm::dmat3& A, double seam) {
  for (;;) {
    const Normal3d nu(randomUnitVector(rng) * std::exp(randomUniform(rng, -3.0, 3.0)));
    const glm::dvec3 world = glm::normalize(mapNormal(inverseTranspose(A), nu).asVector());
    if (std::abs(glm::dot(world, samplingAxes<double>()[2])) > seam) return {nu, world};
  }
}

// The modeling-space frame of nu through A's metric.
SamplingFrame<glm::dvec3> modelFrame(const glm::dmat3& A, const Normal3d& nu) {
  const glm::dmat3 inverseFactorT = glm::transpose(glm::inverse(metricFactor(A)));
  return metricSamplingFrame(inverseFactorT, glm::inverse(A), nu);
}

TEST(SamplingFrame, TheWorldFrameIsRightHandedAndOrthonormal) {
  const glm::dmat3 f = samplingAxes<double>();
  EXPECT_LT(test::maxAbsDifference(glm::transpose(f) * f, glm::dmat3(1.0)), 4 * kEps);
  EXPECT_NEAR(glm::determinant(f), 1.0, 4 * kEps);
  std::mt19937_64 rng(test::testSeed());
  for (int i = 0; i < 10000; ++i) {
    glm::dvec3 n = randomUnitVector(rng);
    if (i % 4 == 0) n = glm::normalize(n - (1 - 1e-9) * glm::dot(n, f[2]) * f[2]);    // seam
    if (i % 4 == 1) n = glm::normalize(f[2] + 1e-9 * n) * (i % 8 == 1 ? 1.0 : -1.0);  // poles
    if (i % 4 == 2 && i % 3 == 0) n = glm::dvec3(i % 5 == 0, i % 5 == 1, i % 5 > 1) * 1.0;
    const SamplingFrame<glm::dvec3> frame = worldSamplingFrame(n);
    SCOPED_TRACE(describe(n));
    EXPECT_NEAR(glm::length(frame.t), 1.0, 8 * kEps);
    EXPECT_NEAR(glm::length(frame.b), 1.0, 8 * kEps);
    EXPECT_NEAR(glm::dot(frame.t, frame.b), 0.0, 8 * kEps);
    EXPECT_NEAR(glm::dot(frame.t, n), 0.0, 8 * kEps);
    EXPECT_NEAR(glm::dot(frame.b, n), 0.0, 8 * kEps);
    EXPECT_LT(maxDifference(glm::cross(frame.t, frame.b), n), 8 * kEps);
    EXPECT_NEAR(frame.seam, std::abs(glm::dot(n, f[2])), 4 * kEps);
    if (HasFailure()) return;
  }
}

// No axis-aligned, 45-degree or cube-diagonal normal, which scenes are full of, lies near the
// frame's seam.
TEST(SamplingFrame, CommonNormalsAreFarFromTheSeam) {
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z) {
        if (x == 0 && y == 0 && z == 0) continue;
        const glm::dvec3 n = glm::normalize(glm::dvec3(x, y, z));
        EXPECT_GT(worldSamplingFrame(n).seam, 0.16) << describe(n);
      }
}

// Rounding bounds, in units of inverseError(A), about 3 times the worst ratio measured with the
// default seed (as tests/geometry/shading_math_test.cpp sets its own): 2.5 for the frame; 14 for
// the local coordinates and the samples (GGX and Blinn-Phong reflect about a half vector, which
// amplifies the local error); 1,800 in clipping space, where the perspective (z_near 0.01, the
// eye ~10 away) cancels ~500 times more than the result and M^{-1} adds its own condition number.

// eq. 35: A (t_m, b_m, n_m) = (t_w, b_w, n_w) to ~eps cond(A), mirrors included; the frame is
// orthonormal in G.
TEST(SamplingFrame, AMapsTheModelFrameOntoTheWorldFrame) {
  std::mt19937_64 rng(test::testSeed() + 2);
  forEveryMatrix([&](const glm::dmat3& A) {
    const double bound = 16 * inverseError(A);
    const glm::dmat3 R = metricFactor(A);
    for (int i = 0; i < kNormals; ++i) {
      const NormalPair n = randomNormal(rng, A, bound);
      const SamplingFrame<glm::dvec3> w = worldSamplingFrame(n.world), m = modelFrame(A, n.model);
      EXPECT_LT(maxDifference(A * m.t, w.t), bound);
      EXPECT_LT(maxDifference(A * m.b, w.b), bound);
      EXPECT_LT(maxDifference(A * m.n, w.n), bound);
      EXPECT_NEAR(m.seam, w.seam, bound);
      EXPECT_NEAR(metricDot(R, m.t, m.t), 1.0, bound);
      EXPECT_NEAR(metricDot(R, m.t, m.b), 0.0, bound);
      EXPECT_NEAR(metricDot(R, m.b, m.n), 0.0, bound);
    }
  });
}

// The local direction of each lobe for the view's local coordinates vLocal and random numbers u.
glm::dvec3 lobeSample(int lobe, const glm::dvec3& vLocal, const glm::dvec2& u) {
  if (lobe == 0) return cosineHemisphereDirection(u);
  const glm::dvec3 h = lobe == 1 ? ggxVisibleNormal(0.3, vLocal, u) : blinnPhongHalfVector(40.0, u);
  return reflectAbout(vLocal, h);
}

// The view vector's local coordinates, computed with G-inner products in modeling space, are the
// world ones, and a sample of every lobe drawn from them, laid out in the model frame and mapped
// by A, is the world-sampled direction for the same random numbers.
TEST(SamplingFrame, AModelSampleMappedByAIsTheWorldSample) {
  std::mt19937_64 rng(test::testSeed() + 3);
  forEveryMatrix([&](const glm::dmat3& A) {
    const double bound = 48 * inverseError(A);
    const glm::dmat3 R = metricFactor(A), objectFromWorld = glm::inverse(A);
    for (int i = 0; i < kNormals; ++i) {
      const NormalPair n = randomNormal(rng, A, bound);
      const SamplingFrame<glm::dvec3> w = worldSamplingFrame(n.world), m = modelFrame(A, n.model);
      glm::dvec3 vWorld = randomUnitVector(rng);
      if (glm::dot(vWorld, n.world) < 0.0) vWorld = -vWorld;
      const glm::dvec3 vModel = objectFromWorld * vWorld;  // unit in G
      const glm::dvec3 localWorld(glm::dot(vWorld, w.t), glm::dot(vWorld, w.b),
                                  glm::dot(vWorld, w.n));
      const glm::dvec3 localModel = toMetricSamplingFrame(R, m, vModel);
      EXPECT_LT(maxDifference(localModel, localWorld), bound);
      const glm::dvec2 u(randomUniform(rng, 0.0, 1.0), randomUniform(rng, 0.0, 1.0));
      for (int lobe = 0; lobe < 3; ++lobe) {
        SCOPED_TRACE(lobe);
        const glm::dvec3 dWorld = fromSamplingFrame(w, lobeSample(lobe, localWorld, u));
        const glm::dvec3 dModel = fromSamplingFrame(m, lobeSample(lobe, localModel, u));
        EXPECT_LT(maxDifference(A * dModel, dWorld), bound);
      }
    }
  });
}

// eq. 36: (C V)^{-1} maps the clip frame onto the world frame, and the dual covectors give a
// clip view direction the world local coordinates.
TEST(SamplingFrame, TheClipFrameIsTheWorldFrameInClippingSpace) {
  const glm::dmat4 M = clipFromWorld(), worldFromClip = glm::inverse(M);
  const glm::dmat3x4 clipFromWorld3(M[0], M[1], M[2]);
  std::mt19937_64 rng(test::testSeed() + 4);
  forEveryMatrix([&](const glm::dmat3& A) {
    const double bound = 8192 * inverseError(A);
    const glm::dmat3x4 normalClip =
        normalClipFromObject(M, glm::dmat4(glm::dvec4(A[0], 0.0), glm::dvec4(A[1], 0.0),
                                           glm::dvec4(A[2], 0.0), glm::dvec4(0.3, -1, 2, 1)));
    for (int i = 0; i < kNormals; ++i) {
      const NormalPair n = randomNormal(rng, A, bound);
      const glm::dvec4 nClip = normalClip * n.model.asVector() /
                               glm::length(mapNormal(inverseTranspose(A), n.model).asVector());
      const ClipSamplingFrame<double> c = clipSamplingFrame(clipFromWorld3, worldFromClip, nClip);
      const SamplingFrame<glm::dvec3> w = worldSamplingFrame(n.world);
      const auto back = [&](const glm::dvec4& v) { return glm::dvec3(worldFromClip * v); };
      EXPECT_LT(maxDifference(back(c.frame.t), w.t), bound);
      EXPECT_LT(maxDifference(back(c.frame.b), w.b), bound);
      EXPECT_LT(maxDifference(back(c.frame.n), w.n), bound);
      const glm::dvec3 v = randomUnitVector(rng);
      const glm::dvec3 local(glm::dot(v, w.t), glm::dot(v, w.b), glm::dot(v, w.n));
      EXPECT_LT(maxDifference(toClipSamplingFrame(c, clipFromWorld3 * v), local), bound);
    }
  });
}

}  // namespace
}  // namespace covariant
