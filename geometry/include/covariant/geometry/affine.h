#pragma once

#include <glm/glm.hpp>

namespace covariant {

// An affine map p' = A p + t (column vectors, M = [A t; 0 1]). Always double precision: normal
// matrices, inverses and classes are derived from it once per instance.
struct Affine {
  glm::dmat3 A{1.0};
  glm::dvec3 t{0.0};

  glm::dvec3 applyPoint(const glm::dvec3& p) const { return A * p + t; }
  glm::dvec3 applyVector(const glm::dvec3& v) const { return A * v; }
  glm::dmat4 toMat4() const;
  static Affine fromMat4(const glm::dmat4& m);  // ignores the last row; callers check it
};

// Composition as a matrix product: (a * b) applies b first.
Affine operator*(const Affine& a, const Affine& b);

// M^{-1} = [A^{-1}  -A^{-1} t; 0 1]. Precondition: det A != 0.
Affine inverse(const Affine& m);

Affine translation(const glm::dvec3& offset);
// Right-handed: counter-clockwise seen from the tip of `axis` (need not be unit, must be non-zero).
Affine rotation(const glm::dvec3& axis, double degrees);
Affine scaling(const glm::dvec3& factors);
// Shear that adds k times coordinate `source` to coordinate `target` (0 = x, 1 = y, 2 = z):
// the scene file's "xy": k is shearing(0, 1, k), meaning x += k y.
Affine shearing(int target, int source, double k);

}  // namespace covariant
