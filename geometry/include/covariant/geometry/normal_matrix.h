#pragma once

// The normal matrix of the derivation, eq. 9-13: every way this project has of getting the map
// of normals from the linear part A of worldFromObject. Normals are covectors: they map by
// A^{-T}, never by A (unless A is rigid). Templated on the scalar (float, double).

#include <covariant/geometry/transform_class.h>

#include <glm/glm.hpp>

namespace covariant {

template <typename T>
using Vec3T = glm::vec<3, T, glm::defaultp>;
template <typename T>
using Vec4T = glm::vec<4, T, glm::defaultp>;
template <typename T>
using Mat3T = glm::mat<3, 3, T, glm::defaultp>;
template <typename T>
using Mat4T = glm::mat<4, 4, T, glm::defaultp>;
// Three columns of a 4x4 matrix: what it does to directions (w = 0).
template <typename T>
using Mat3x4T = glm::mat<3, 4, T, glm::defaultp>;

// eq. 9: n_w = A^{-T} n_m, through GLM's general 3x3 inverse.
template <typename T>
Mat3T<T> inverseTranspose(const Mat3T<T>& A) {
  return glm::transpose(glm::inverse(A));
}

// eq. 9 by the 4x4 route: (M^{-1})^T, upper-left 3x3. Kept for benchmarks and tests.
template <typename T>
Mat3T<T> inverseTransposeVia4x4(const Mat4T<T>& M) {
  return Mat3T<T>(glm::transpose(glm::inverse(M)));
}

// eq. 10: cof(A) = det(A) A^{-T}; columns a1 x a2, a2 x a0, a0 x a1. No division.
template <typename T>
Mat3T<T> cofactor(const Mat3T<T>& A) {
  return Mat3T<T>(glm::cross(A[1], A[2]), glm::cross(A[2], A[0]), glm::cross(A[0], A[1]));
}

// eq. 11: sign(det A) cof(A), which maps outward normals to outward normals, up to length
// (normalise after); det A = a0 . (a1 x a2) is the first column's dot with cof's first column.
template <typename T>
Mat3T<T> orientedCofactor(const Mat3T<T>& A) {
  const Mat3T<T> cof = cofactor(A);
  return glm::dot(A[0], cof[0]) < T(0) ? -cof : cof;
}

// eq. 13: for a rigid A (A^T A = I) the inverse is the transpose, so normals map by A itself.
// `objectFromWorldOf` is A^{-1}: A^T when the class says rigid, else the general inverse.
template <typename T>
Mat3T<T> objectFromWorldOf(const Mat3T<T>& A, const TransformClass& transformClass) {
  return transformClass.metric == MetricClass::kRigid ? glm::transpose(A) : glm::inverse(A);
}

// The normal matrix A^{-T}: A itself for a rigid A (eq. 13), else eq. 9.
template <typename T>
Mat3T<T> normalMatrixOf(const Mat3T<T>& A, const TransformClass& transformClass) {
  return transformClass.metric == MetricClass::kRigid ? A : inverseTranspose(A);
}

}  // namespace covariant
