#include <covariant/geometry/normal_matrix.h>

namespace covariant {

glm::dmat3 inverseTranspose(const glm::dmat3& A) {
  return glm::transpose(glm::inverse(A));
}

glm::dmat3 inverseTransposeVia4x4(const glm::dmat4& M) {
  return glm::dmat3(glm::transpose(glm::inverse(M)));
}

namespace {

// cof(A) = det(A) A^{-T}: columns a1 x a2, a2 x a0, a0 x a1 (the adjoint of the derivation).
template <typename Mat>
Mat cofactorOf(const Mat& A) {
  return Mat(glm::cross(A[1], A[2]), glm::cross(A[2], A[0]), glm::cross(A[0], A[1]));
}

// sign(det A) cof(A); det A = a0 . (a1 x a2) is the first column's dot with cof's first column.
template <typename Mat>
Mat orientedCofactorOf(const Mat& A) {
  const Mat cof = cofactorOf(A);
  return glm::dot(A[0], cof[0]) < 0 ? -cof : cof;
}

}  // namespace

glm::dmat3 cofactor(const glm::dmat3& A) {
  return cofactorOf(A);
}
glm::dmat3 orientedCofactor(const glm::dmat3& A) {
  return orientedCofactorOf(A);
}
glm::mat3 cofactor(const glm::mat3& A) {
  return cofactorOf(A);
}
glm::mat3 orientedCofactor(const glm::mat3& A) {
  return orientedCofactorOf(A);
}

}  // namespace covariant
