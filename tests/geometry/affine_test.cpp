#include <covariant/geometry/affine.h>

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "random_matrices.h"

namespace covariant {
namespace {

using test::describe;
using test::kAllMatrixKinds;
using test::MatrixKind;
using test::maxAbsDifference;
using test::randomMatrix;
using test::randomUnitVector;
using test::seedTrace;
using test::testSeed;

constexpr double kTol = 1e-12;

void expectNear(const glm::dvec3& actual, const glm::dvec3& expected, double tol = kTol) {
  EXPECT_LE(glm::length(actual - expected), tol)
      << "actual " << describe(actual) << ", expected " << describe(expected);
}

Affine randomAffine(std::mt19937_64& rng, MatrixKind kind, bool mirror) {
  return Affine{randomMatrix(rng, kind, mirror), 10.0 * randomUnitVector(rng)};
}

TEST(Affine, DefaultIsIdentity) {
  const Affine m;
  EXPECT_EQ(m.A, glm::dmat3(1.0));
  EXPECT_EQ(m.t, glm::dvec3(0.0));
  EXPECT_EQ(m.toMat4(), glm::dmat4(1.0));
}

TEST(Affine, ApplyPointTranslatesAndApplyVectorDoesNot) {
  const Affine m = translation({1.0, 2.0, 3.0});
  EXPECT_EQ(m.applyPoint({1.0, 1.0, 1.0}), glm::dvec3(2.0, 3.0, 4.0));
  EXPECT_EQ(m.applyVector({1.0, 1.0, 1.0}), glm::dvec3(1.0, 1.0, 1.0));
}

TEST(Affine, CompositionAppliesTheRightOperandFirst) {
  const Affine move = translation({1.0, 0.0, 0.0});
  const Affine scale = scaling({2.0, 2.0, 2.0});
  // Scale first, then move: (1,0,0) -> (2,0,0) -> (3,0,0). The other order would give (4,0,0).
  EXPECT_EQ((move * scale).applyPoint({1.0, 0.0, 0.0}), glm::dvec3(3.0, 0.0, 0.0));
  EXPECT_EQ((scale * move).applyPoint({1.0, 0.0, 0.0}), glm::dvec3(4.0, 0.0, 0.0));
}

TEST(Affine, CompositionIsTheMatrixProduct) {
  const std::uint64_t seed = testSeed();
  SCOPED_TRACE(seedTrace(seed));
  std::mt19937_64 rng(seed);
  for (const MatrixKind kind : kAllMatrixKinds) {
    for (const bool mirror : {false, true}) {
      SCOPED_TRACE(describe(kind, mirror));
      for (int i = 0; i < 200; ++i) {
        const Affine a = randomAffine(rng, kind, mirror), b = randomAffine(rng, kind, mirror);
        SCOPED_TRACE("a: " + describe(a.A) + "; b: " + describe(b.A));
        const glm::dvec3 p = 3.0 * randomUnitVector(rng);
        expectNear((a * b).applyPoint(p), a.applyPoint(b.applyPoint(p)), 1e-10);
        const glm::dmat4 product = a.toMat4() * b.toMat4();
        const glm::dmat4 composed = (a * b).toMat4();
        for (int c = 0; c < 4; ++c)
          for (int r = 0; r < 4; ++r) ASSERT_NEAR(composed[c][r], product[c][r], 1e-10);
      }
    }
  }
}

TEST(Affine, InverseTimesMatrixIsIdentity) {
  const std::uint64_t seed = testSeed();
  SCOPED_TRACE(seedTrace(seed));
  std::mt19937_64 rng(seed);
  for (const MatrixKind kind : kAllMatrixKinds) {
    for (const bool mirror : {false, true}) {
      SCOPED_TRACE(describe(kind, mirror));
      for (int i = 0; i < 500; ++i) {
        const Affine m = randomAffine(rng, kind, mirror);
        SCOPED_TRACE(describe(m.A) + ", t = " + describe(m.t));
        for (const Affine& product : {inverse(m) * m, m * inverse(m)}) {
          ASSERT_LE(maxAbsDifference(product.A, glm::dmat3(1.0)), 1e-12);
          ASSERT_LE(glm::length(product.t), 1e-11);
        }
        const glm::dvec3 p = 3.0 * randomUnitVector(rng);
        expectNear(inverse(m).applyPoint(m.applyPoint(p)), p, 1e-11);
      }
    }
  }
}

TEST(Affine, InverseOfTranslationIsNegatedTranslation) {
  const Affine inv = inverse(translation({1.0, -2.0, 3.0}));
  EXPECT_EQ(inv.A, glm::dmat3(1.0));
  EXPECT_EQ(inv.t, glm::dvec3(-1.0, 2.0, -3.0));
}

TEST(Affine, RotationIsRightHanded) {
  // Counter-clockwise seen from the tip of the axis: x -> y about z, y -> z about x, z -> x
  // about y.
  expectNear(rotation({0.0, 0.0, 1.0}, 90.0).applyPoint({1.0, 0.0, 0.0}), {0.0, 1.0, 0.0});
  expectNear(rotation({1.0, 0.0, 0.0}, 90.0).applyPoint({0.0, 1.0, 0.0}), {0.0, 0.0, 1.0});
  expectNear(rotation({0.0, 1.0, 0.0}, 90.0).applyPoint({0.0, 0.0, 1.0}), {1.0, 0.0, 0.0});
  // The axis need not be unit; a negative angle turns the other way.
  expectNear(rotation({0.0, 0.0, 5.0}, 90.0).applyPoint({1.0, 0.0, 0.0}), {0.0, 1.0, 0.0});
  expectNear(rotation({0.0, 0.0, 1.0}, -90.0).applyPoint({1.0, 0.0, 0.0}), {0.0, -1.0, 0.0});
  expectNear(rotation({0.0, 0.0, -1.0}, 90.0).applyPoint({1.0, 0.0, 0.0}), {0.0, -1.0, 0.0});
  expectNear(rotation({1.0, 1.0, 1.0}, 120.0).applyPoint({1.0, 0.0, 0.0}), {0.0, 1.0, 0.0});
  EXPECT_EQ(rotation({0.0, 0.0, 1.0}, 90.0).t, glm::dvec3(0.0));
}

TEST(Affine, RandomRotationsAreProperOrthogonalAndFixTheirAxis) {
  const std::uint64_t seed = testSeed();
  SCOPED_TRACE(seedTrace(seed));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-360.0, 360.0);
  for (int i = 0; i < 1000; ++i) {
    const glm::dvec3 axis = randomUnitVector(rng) * 3.0;
    const double degrees = angle(rng);
    SCOPED_TRACE("axis " + describe(axis) + ", degrees " + std::to_string(degrees));
    const glm::dmat3 R = rotation(axis, degrees).A;
    ASSERT_LE(maxAbsDifference(glm::transpose(R) * R, glm::dmat3(1.0)), kTol);
    ASSERT_NEAR(glm::determinant(R), 1.0, kTol);
    expectNear(R * axis, axis, 1e-12 * 3.0);
    // trace = 1 + 2 cos(angle)
    const double radians = degrees * 3.14159265358979323846 / 180.0;
    ASSERT_NEAR(R[0][0] + R[1][1] + R[2][2], 1.0 + 2.0 * std::cos(radians), kTol);
    // Composition adds angles about the same axis.
    const glm::dmat3 twice = (rotation(axis, degrees) * rotation(axis, degrees)).A;
    ASSERT_LE(maxAbsDifference(twice, rotation(axis, 2.0 * degrees).A), 1e-12);
  }
}

TEST(Affine, ScalingScalesEachAxis) {
  const Affine s = scaling({2.0, 3.0, -4.0});
  EXPECT_EQ(s.applyPoint({1.0, 1.0, 1.0}), glm::dvec3(2.0, 3.0, -4.0));
  EXPECT_EQ(s.applyVector({1.0, 0.0, 0.0}), glm::dvec3(2.0, 0.0, 0.0));
  EXPECT_EQ(s.t, glm::dvec3(0.0));
  EXPECT_DOUBLE_EQ(glm::determinant(s.A), -24.0);
}

TEST(Affine, ShearingAddsSourceToTarget) {
  // The scene file's "xy": k is shearing(0, 1, k): x += k y.
  const Affine xy = shearing(0, 1, 0.5);
  EXPECT_EQ(xy.applyPoint({1.0, 2.0, 3.0}), glm::dvec3(2.0, 2.0, 3.0));
  EXPECT_EQ(xy.applyPoint({0.0, 1.0, 0.0}), glm::dvec3(0.5, 1.0, 0.0));
  EXPECT_EQ(xy.applyPoint({1.0, 0.0, 0.0}), glm::dvec3(1.0, 0.0, 0.0));
  EXPECT_EQ(xy.t, glm::dvec3(0.0));
  EXPECT_DOUBLE_EQ(glm::determinant(xy.A), 1.0);
  // Every (target, source) pair.
  for (int target = 0; target < 3; ++target) {
    for (int source = 0; source < 3; ++source) {
      if (target == source) continue;
      SCOPED_TRACE("target " + std::to_string(target) + ", source " + std::to_string(source));
      const glm::dvec3 p(1.0, 2.0, 3.0);
      glm::dvec3 expected = p;
      expected[target] += 2.0 * p[source];
      EXPECT_EQ(shearing(target, source, 2.0).applyPoint(p), expected);
    }
  }
}

TEST(Affine, Mat4RoundTrip) {
  const std::uint64_t seed = testSeed();
  SCOPED_TRACE(seedTrace(seed));
  std::mt19937_64 rng(seed);
  for (const MatrixKind kind : kAllMatrixKinds) {
    for (const bool mirror : {false, true}) {
      const Affine m = randomAffine(rng, kind, mirror);
      SCOPED_TRACE(describe(m.A));
      const glm::dmat4 M = m.toMat4();
      for (int c = 0; c < 3; ++c) {
        for (int r = 0; r < 3; ++r) EXPECT_EQ(M[c][r], m.A[c][r]);
        EXPECT_EQ(M[c][3], 0.0);
      }
      EXPECT_EQ(M[3], glm::dvec4(m.t, 1.0));
      const Affine back = Affine::fromMat4(M);
      EXPECT_EQ(back.A, m.A);
      EXPECT_EQ(back.t, m.t);
      const glm::dvec3 p = randomUnitVector(rng);
      const glm::dvec4 viaMat4 = M * glm::dvec4(p, 1.0);
      expectNear(glm::dvec3(viaMat4), m.applyPoint(p), 1e-12);
      EXPECT_EQ(viaMat4.w, 1.0);
    }
  }
}

}  // namespace
}  // namespace covariant
