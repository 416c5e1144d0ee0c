#include <covariant/geometry/transform_class.h>

#include <covariant/geometry/shading_math.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace covariant {

TransformClass classify(const glm::dmat3& A, double tolerance) {
  TransformClass result;
  result.mirror = glm::determinant(A) < 0.0;
  const glm::dmat3 G = firstFundamentalMatrix(A);  // the metric of modeling space
  const double s2 = (G[0][0] + G[1][1] + G[2][2]) / 3.0;
  double deviation = 0.0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      deviation = std::max(deviation, std::abs(G[c][r] - (r == c ? s2 : 0.0)));
  if (!(deviation <= tolerance * s2)) {
    result.metric = MetricClass::kAnisotropic;
  } else {
    result.metric =
        std::abs(s2 - 1.0) <= tolerance ? MetricClass::kRigid : MetricClass::kSimilarity;
  }
  return result;
}

std::string_view toString(MetricClass metric) {
  switch (metric) {
    case MetricClass::kRigid:
      return "rigid";
    case MetricClass::kSimilarity:
      return "similarity";
    case MetricClass::kAnisotropic:
      return "anisotropic";
  }
  return "?";
}

// One-sided (Hestenes) Jacobi: rotate pairs of columns of A until they are orthogonal; the
// singular values are then the column lengths. Working on A rather than on G = A^T A keeps
// small singular values accurate to about eps * sigma_max (through G they carry an error of
// about sqrt(eps) * sigma_max, so a singular A looked like cond ~ 1e8).
glm::dvec3 singularValues(const glm::dmat3& A) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  glm::dmat3 U = A;
  for (int sweep = 0; sweep < 60; ++sweep) {
    bool rotated = false;
    for (int p = 0; p < 2; ++p) {
      for (int q = p + 1; q < 3; ++q) {
        const double alpha = glm::dot(U[p], U[p]), beta = glm::dot(U[q], U[q]);
        const double gamma = glm::dot(U[p], U[q]);
        if (gamma == 0.0 || std::abs(gamma) <= eps * std::sqrt(alpha * beta)) continue;
        rotated = true;
        const double zeta = (beta - alpha) / (2.0 * gamma);
        const double t = (zeta >= 0 ? 1.0 : -1.0) / (std::abs(zeta) + std::sqrt(1.0 + zeta * zeta));
        const double c = 1.0 / std::sqrt(1.0 + t * t), s = c * t;
        const glm::dvec3 up = U[p], uq = U[q];
        U[p] = c * up - s * uq;
        U[q] = s * up + c * uq;
      }
    }
    if (!rotated) break;
  }
  glm::dvec3 sv(glm::length(U[0]), glm::length(U[1]), glm::length(U[2]));
  if (sv.x < sv.y) std::swap(sv.x, sv.y);
  if (sv.y < sv.z) std::swap(sv.y, sv.z);
  if (sv.x < sv.y) std::swap(sv.x, sv.y);
  return sv;
}

double conditionNumber(const glm::dmat3& A) {
  const glm::dvec3 sv = singularValues(A);
  // Singular to working precision: sigma_min within rounding (3 eps, numpy's rank rule for
  // 3x3) of sigma_max. An exactly singular A computed in floating point lands there.
  constexpr double kRankTolerance = 3.0 * std::numeric_limits<double>::epsilon();
  if (!(sv.z > kRankTolerance * sv.x) || !std::isfinite(sv.x))
    return std::numeric_limits<double>::infinity();
  return sv.x / sv.z;
}

}  // namespace covariant
