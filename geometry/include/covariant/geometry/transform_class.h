#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <string_view>

namespace covariant {

// How the metric G = A^T A of a linear map compares with the identity.
enum class MetricClass : std::uint8_t {
  kRigid,        // A^T A = I: rotations (and reflections)
  kSimilarity,   // A^T A = s^2 I, s != 1: uniform scale times rigid
  kAnisotropic,  // anything else: non-uniform scale, shear
};

struct TransformClass {
  MetricClass metric = MetricClass::kRigid;
  bool mirror = false;  // det A < 0
  bool isSimilarity() const { return metric != MetricClass::kAnisotropic; }
};

// Relative tolerance on G against s^2 I, with s^2 = trace(G)/3.
inline constexpr double kClassTolerance = 1e-9;

TransformClass classify(const glm::dmat3& A, double tolerance = kClassTolerance);

std::string_view toString(MetricClass metric);

// Singular values of A in descending order (square roots of the eigenvalues of A^T A),
// computed on A itself so that small ones are accurate to about eps * sigma_max.
glm::dvec3 singularValues(const glm::dmat3& A);

// 2-norm condition number sigma_max / sigma_min; +infinity when A is singular to working
// precision (sigma_min <= 3 eps sigma_max, which is where an exactly singular A lands).
double conditionNumber(const glm::dmat3& A);

}  // namespace covariant
