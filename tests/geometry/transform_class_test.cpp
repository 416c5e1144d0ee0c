#include <covariant/geometry/affine.h>
#include <covariant/geometry/transform_class.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "random_matrices.h"

namespace covariant {
namespace {

using test::describe;
using test::MatrixKind;
using test::randomLogUniform;
using test::randomMatrix;
using test::randomRotation;
using test::seedTrace;
using test::testSeed;

glm::dmat3 diag(double a, double b, double c) {
  glm::dmat3 D(1.0);
  D[0][0] = a;
  D[1][1] = b;
  D[2][2] = c;
  return D;
}

MetricClass expectedMetric(MatrixKind kind) {
  switch (kind) {
    case MatrixKind::kRigid:
      return MetricClass::kRigid;
    case MatrixKind::kSimilarity:
      return MetricClass::kSimilarity;
    case MatrixKind::kAnisotropic:
    case MatrixKind::kShear:
      return MetricClass::kAnisotropic;
  }
  return MetricClass::kAnisotropic;
}

TEST(TransformClass, SimpleMatrices) {
  struct Case {
    const char* name;
    glm::dmat3 A;
    MetricClass metric;
    bool mirror;
  };
  const Case cases[] = {
      {"identity", glm::dmat3(1.0), MetricClass::kRigid, false},
      {"rotation", rotation({1.0, 2.0, 3.0}, 37.0).A, MetricClass::kRigid, false},
      {"reflection x", diag(-1.0, 1.0, 1.0), MetricClass::kRigid, true},
      {"point reflection", diag(-1.0, -1.0, -1.0), MetricClass::kRigid, true},
      {"rotation by 180 (det +1)", diag(-1.0, -1.0, 1.0), MetricClass::kRigid, false},
      {"uniform scale 2", diag(2.0, 2.0, 2.0), MetricClass::kSimilarity, false},
      {"uniform scale 0.5 mirrored", diag(0.5, -0.5, 0.5), MetricClass::kSimilarity, true},
      {"non-uniform scale", diag(3.0, 1.0, 0.2), MetricClass::kAnisotropic, false},
      {"non-uniform mirror", diag(3.0, -1.0, 0.2), MetricClass::kAnisotropic, true},
      {"shear xy", shearing(0, 1, 0.5).A, MetricClass::kAnisotropic, false},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const TransformClass k = classify(c.A);
    EXPECT_EQ(k.metric, c.metric) << toString(k.metric);
    EXPECT_EQ(k.mirror, c.mirror);
    EXPECT_EQ(k.isSimilarity(), c.metric != MetricClass::kAnisotropic);
  }
}

TEST(TransformClass, RandomMatricesOfEveryClass) {
  const std::uint64_t seed = testSeed();
  SCOPED_TRACE(seedTrace(seed));
  std::mt19937_64 rng(seed);
  for (const MatrixKind kind : test::kAllMatrixKinds) {
    for (const bool mirror : {false, true}) {
      SCOPED_TRACE(describe(kind, mirror));
      for (int i = 0; i < 1000; ++i) {
        const glm::dmat3 A = randomMatrix(rng, kind, mirror);
        SCOPED_TRACE(describe(A));
        const TransformClass k = classify(A);
        ASSERT_EQ(k.metric, expectedMetric(kind)) << toString(k.metric);
        ASSERT_EQ(k.mirror, mirror);
      }
    }
  }
}

TEST(TransformClass, ToleranceAbsorbsRoundingButNotRealAnisotropy) {
  const glm::dmat3 R = rotation({0.3, -1.0, 0.2}, 71.0).A;
  // Rounding-level noise keeps the class.
  EXPECT_EQ(classify(R * diag(1.0, 1.0, 1.0 + 1e-13)).metric, MetricClass::kRigid);
  EXPECT_EQ(classify((1.0 + 1e-12) * R).metric, MetricClass::kRigid);
  EXPECT_EQ(classify(2.0 * R * diag(1.0, 1.0, 1.0 + 1e-13)).metric, MetricClass::kSimilarity);
  // 1e-6 is real anisotropy at the default tolerance ...
  EXPECT_EQ(classify(R * diag(1.0, 1.0, 1.0 + 1e-6)).metric, MetricClass::kAnisotropic);
  EXPECT_EQ(classify((1.0 + 1e-6) * R).metric, MetricClass::kSimilarity);
  // ... and is absorbed by a looser one.
  EXPECT_EQ(classify(R * diag(1.0, 1.0, 1.0 + 1e-6), 1e-3).metric, MetricClass::kRigid);
  EXPECT_EQ(classify((1.0 + 1e-6) * R, 1e-3).metric, MetricClass::kRigid);
  EXPECT_EQ(classify(3.0 * R * diag(1.0, 1.0, 1.0 + 1e-6), 1e-3).metric, MetricClass::kSimilarity);
  // Zero tolerance: only exact matrices qualify.
  EXPECT_EQ(classify(glm::dmat3(1.0), 0.0).metric, MetricClass::kRigid);
  EXPECT_EQ(classify(diag(2.0, 2.0, 2.0), 0.0).metric, MetricClass::kSimilarity);
  EXPECT_EQ(classify(diag(1.0, 1.0, 1.0 + 1e-15), 0.0).metric, MetricClass::kAnisotropic);
}

// The similarity test is relative to the scale: tiny and huge uniform scales are similarities,
// and the same relative anisotropy is anisotropic at any scale.
TEST(TransformClass, ToleranceIsRelativeToTheScale) {
  const glm::dmat3 R = rotation({1.0, 1.0, 0.0}, 20.0).A;
  for (const double s : {1e-6, 1e-3, 10.0, 1e3, 1e6}) {
    SCOPED_TRACE("scale " + std::to_string(s));
    EXPECT_EQ(classify(s * R).metric, MetricClass::kSimilarity);
    EXPECT_EQ(classify(s * R * diag(1.0, 1.0, 1.0 + 1e-13)).metric, MetricClass::kSimilarity);
    EXPECT_EQ(classify(s * R * diag(1.0, 1.0, 1.01)).metric, MetricClass::kAnisotropic);
  }
}

TEST(TransformClass, ToString) {
  EXPECT_EQ(toString(MetricClass::kRigid), "rigid");
  EXPECT_EQ(toString(MetricClass::kSimilarity), "similarity");
  EXPECT_EQ(toString(MetricClass::kAnisotropic), "anisotropic");
}

TEST(SingularValues, OfADiagonalMatrixAreItsSortedAbsoluteEntries) {
  const glm::dvec3 sv = singularValues(diag(3.0, -2.0, 0.5));
  EXPECT_DOUBLE_EQ(sv.x, 3.0);
  EXPECT_DOUBLE_EQ(sv.y, 2.0);
  EXPECT_DOUBLE_EQ(sv.z, 0.5);
  const glm::dvec3 permuted = singularValues(diag(0.5, 3.0, -2.0));
  EXPECT_DOUBLE_EQ(permuted.x, 3.0);
  EXPECT_DOUBLE_EQ(permuted.y, 2.0);
  EXPECT_DOUBLE_EQ(permuted.z, 0.5);
  const glm::dvec3 identity = singularValues(glm::dmat3(1.0));
  EXPECT_EQ(identity, glm::dvec3(1.0));
}

TEST(SingularValues, OfRotatedDiagonalAreTheDiagonal) {
  const std::uint64_t seed = testSeed();
  SCOPED_TRACE(seedTrace(seed));
  std::mt19937_64 rng(seed);
  for (int i = 0; i < 1000; ++i) {
    glm::dvec3 d(randomLogUniform(rng, 0.01, 100.0), randomLogUniform(rng, 0.01, 100.0),
                 randomLogUniform(rng, 0.01, 100.0));
    if (i % 10 == 0) d.y = d.x;  // repeated singular values
    const glm::dmat3 R1 = randomRotation(rng), R2 = randomRotation(rng);
    const glm::dmat3 A = R1 * diag(d.x, i % 2 ? -d.y : d.y, d.z) * R2;
    SCOPED_TRACE(describe(A));
    std::sort(&d[0], &d[0] + 3, [](double a, double b) { return a > b; });
    const glm::dvec3 sv = singularValues(A);
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(sv[k], d[k], 1e-12 * d.x) << "k = " << k;
    // Condition number relative error is about eps * cond(A)^2 through A^T A.
    const double expectedCondition = d.x / d.z;
    ASSERT_NEAR(conditionNumber(A), expectedCondition,
                1e-12 * expectedCondition * expectedCondition);
  }
}

TEST(ConditionNumber, OfSimpleMatrices) {
  EXPECT_DOUBLE_EQ(conditionNumber(glm::dmat3(1.0)), 1.0);
  EXPECT_DOUBLE_EQ(conditionNumber(diag(3.0, -2.0, 0.5)), 6.0);
  EXPECT_NEAR(conditionNumber(rotation({1.0, 2.0, 3.0}, 40.0).A), 1.0, 1e-12);
  EXPECT_NEAR(conditionNumber(5.0 * rotation({1.0, 2.0, 3.0}, 40.0).A), 1.0, 1e-12);
}

// Badly conditioned is not singular: small singular values are accurate to about
// eps * sigma_max, so cond = 1e10 comes out as 1e10 (through A^T A it would be lost).
TEST(ConditionNumber, OfANearlySingularMatrixIsLargeButFinite) {
  EXPECT_DOUBLE_EQ(conditionNumber(diag(1.0, 1.0, 1e-10)), 1e10);
  const std::uint64_t seed = testSeed();
  SCOPED_TRACE(seedTrace(seed));
  std::mt19937_64 rng(seed);
  for (const double smallest : {1e-6, 1e-10, 1e-13}) {
    for (int i = 0; i < 100; ++i) {
      const glm::dmat3 A = randomRotation(rng) * diag(2.0, 1.0, smallest) * randomRotation(rng);
      SCOPED_TRACE(describe(A));
      const double expected = 2.0 / smallest;
      // sigma_min carries an absolute error of a few eps * sigma_max.
      ASSERT_NEAR(conditionNumber(A), expected, expected * 20.0 * 2.2e-16 * 2.0 / smallest);
      ASSERT_NEAR(singularValues(A).z, smallest, 20.0 * 2.2e-16 * 2.0);
    }
  }
}

TEST(ConditionNumber, OfASingularMatrixIsInfinite) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(conditionNumber(glm::dmat3(0.0)), inf);
  EXPECT_EQ(conditionNumber(diag(1.0, 2.0, 0.0)), inf);
  EXPECT_EQ(conditionNumber(diag(0.0, 0.0, 5.0)), inf);
  // Two equal columns.
  const glm::dvec3 a(1.0, 2.0, 3.0);
  EXPECT_EQ(conditionNumber(glm::dmat3(a, a, glm::dvec3(0.0, 1.0, -1.0))), inf);
  // A projection onto a plane, in rotated frames: rank 2 but not exactly diagonal.
  const std::uint64_t seed = testSeed();
  SCOPED_TRACE(seedTrace(seed));
  std::mt19937_64 rng(seed);
  for (int i = 0; i < 200; ++i) {
    const glm::dmat3 A = randomRotation(rng) * diag(3.0, 1.0, 0.0) * randomRotation(rng);
    SCOPED_TRACE(describe(A));
    ASSERT_EQ(conditionNumber(A), inf);
  }
}

}  // namespace
}  // namespace covariant
