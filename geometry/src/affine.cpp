#include <covariant/geometry/affine.h>

#include <cmath>
#include <glm/gtc/constants.hpp>

namespace covariant {

glm::dmat4 Affine::toMat4() const {
  glm::dmat4 m(A);
  m[3] = glm::dvec4(t, 1.0);
  return m;
}

Affine Affine::fromMat4(const glm::dmat4& m) {
  return Affine{glm::dmat3(m), glm::dvec3(m[3])};
}

// [A t] [B s] = [AB  As + t]
Affine operator*(const Affine& a, const Affine& b) {
  return Affine{a.A * b.A, a.A * b.t + a.t};
}

// M^{-1} = [A^{-1}  -A^{-1} t]
Affine inverse(const Affine& m) {
  const glm::dmat3 inv = glm::inverse(m.A);
  return Affine{inv, -(inv * m.t)};
}

Affine translation(const glm::dvec3& offset) {
  return Affine{glm::dmat3(1.0), offset};
}

// Rodrigues: R = cos I + sin [k]x + (1 - cos) k k^T.
Affine rotation(const glm::dvec3& axis, double degrees) {
  const glm::dvec3 k = glm::normalize(axis);
  const double radians = degrees * glm::pi<double>() / 180.0;
  const double c = std::cos(radians), s = std::sin(radians), C = 1.0 - c;
  glm::dmat3 R;
  // GLM is column-major: R[col][row].
  R[0] = {c + k.x * k.x * C, k.y * k.x * C + k.z * s, k.z * k.x * C - k.y * s};
  R[1] = {k.x * k.y * C - k.z * s, c + k.y * k.y * C, k.z * k.y * C + k.x * s};
  R[2] = {k.x * k.z * C + k.y * s, k.y * k.z * C - k.x * s, c + k.z * k.z * C};
  return Affine{R, glm::dvec3(0.0)};
}

Affine scaling(const glm::dvec3& factors) {
  glm::dmat3 S(1.0);
  S[0][0] = factors.x;
  S[1][1] = factors.y;
  S[2][2] = factors.z;
  return Affine{S, glm::dvec3(0.0)};
}

Affine shearing(int target, int source, double k) {
  glm::dmat3 H(1.0);
  H[source][target] = k;  // row `target`, column `source`
  return Affine{H, glm::dvec3(0.0)};
}

}  // namespace covariant
