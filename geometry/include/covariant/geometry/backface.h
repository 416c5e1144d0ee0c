#pragma once

// Back-face culling of the derivation in its four spaces: modeling, world, viewing, clipping.
//
// A triangle's plane is the covector pi_m = (n, -n . p0) of its modeling-space winding
// (planeOfTriangle, eq. 22-23): prototypes are wound counter-clockwise from outside, so pi_m is
// outward. Planes are covectors and map by the inverse transpose of the point map, which keeps
// outward outward even for mirrors (det A < 0): no flip is needed anywhere here. Only a plane
// recomputed from the winding of world-space (baked) vertices would need one.
//
// Every space computes the same number, pi . e = pi_m . e_m, in exact arithmetic; the spaces
// differ in what is computed once per instance (the setup structs) and once per triangle (the
// backFacing overloads). A triangle is back-facing unless pi . e > 0; edge-on counts as back.

#include <covariant/geometry/affine.h>
#include <covariant/geometry/plane.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <glm/glm.hpp>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace covariant {

enum class CullSpace { kModeling, kWorld, kViewing, kClipping };
inline constexpr CullSpace kAllCullSpaces[] = {CullSpace::kModeling, CullSpace::kWorld,
                                               CullSpace::kViewing, CullSpace::kClipping};

// "modeling", "world", "viewing", "clipping" (the names users type).
std::string_view toString(CullSpace space);
std::optional<CullSpace> parseCullSpace(std::string_view name);
// "modeling|world|viewing|clipping", for messages.
std::string cullSpaceNames();

// The camera as the four tests need it, built once per frame.
struct CullCamera {
  glm::dvec3 eyeWorld{0.0};      // e_w
  Affine viewFromWorld;          // V = [B s; 0 1]
  glm::dmat4 planeClipFromView;  // C^{-T}
  glm::dvec4 eyeClip{0.0};       // C (0,0,0,1)^T
};

// V and C as 4x4 matrices (C may be any invertible projection). V must be affine with
// V e_w = 0; C^{-T} is the one 4x4 inverse, once per frame, never per instance.
CullCamera makeCullCamera(const glm::dvec3& eyeWorld, const glm::dmat4& viewFromWorld,
                          const glm::dmat4& clipFromView);

// (eq. 25) e_m = M^{-1} e_w through the 3x3 inverse: (A^{-1}(e_w - t), 1), no 4x4 inverse.
glm::dvec4 eyeInObjectSpace(const Affine& worldFromObject, const glm::dvec3& eyeWorld);

// (eq. 26) M^{-T} of the partition M = [A t; 0 1]: [A^{-T} 0; -(A^{-1} t)^T 1], from A^{-1} alone.
glm::dmat4 inverseTransposeOf(const Affine& pointMap);

// (eq. 28) The eye in viewing space is the origin.
inline constexpr glm::dvec4 kEyeInViewingSpace{0.0, 0.0, 0.0, 1.0};

// (eq. 31) The partition V = [B s; 0 1] of an affine viewing matrix.
Affine partitionView(const glm::dmat4& viewFromWorld);

// (eq. 32) V M = [B A, B t + s; 0 1].
Affine viewFromObject(const Affine& viewFromWorld, const Affine& worldFromObject);

// The eye in clipping space, C (0,0,0,1)^T: C's last column, a point at infinity (w = 0) for a
// perspective projection.
glm::dvec4 eyeInClippingSpace(const glm::dmat4& clipFromView);

// Per-instance setup, one struct per space.
struct ObjectSpaceCull {
  glm::dvec4 eye;  // e_m
};
struct WorldSpaceCull {
  glm::dmat4 planeFromObject;  // M^{-T}
  glm::dvec4 eye;              // (e_w, 1)
};
// The test reads only the last row of (V M)^{-T}, which is e_m^T (the last column of (V M)^{-1}):
// per triangle it costs what modeling space costs, per instance more.
struct ViewingSpaceCull {
  glm::dmat4 planeFromObject;  // (V M)^{-T}; the eye is the origin
};
struct ClippingSpaceCull {
  glm::dmat4 planeFromObject;  // (C V M)^{-T} = C^{-T} (V M)^{-T}
  glm::dvec4 eye;              // C (0,0,0,1)^T
};

ObjectSpaceCull setupObjectSpaceCull(const Affine& worldFromObject, const CullCamera& camera);
WorldSpaceCull setupWorldSpaceCull(const Affine& worldFromObject, const CullCamera& camera);
ViewingSpaceCull setupViewingSpaceCull(const Affine& worldFromObject, const CullCamera& camera);
ClippingSpaceCull setupClippingSpaceCull(const Affine& worldFromObject, const CullCamera& camera);

// The plane in each space (modeling: as it is).
inline Plane planeIn(const ObjectSpaceCull&, const Plane& pm) {
  return pm;
}
// (eq. 27) pi_w = M^{-T} pi_m.
inline Plane planeIn(const WorldSpaceCull& s, const Plane& pm) {
  return s.planeFromObject * pm;
}
// (eq. 29) pi_v = (V M)^{-T} pi_m.
inline Plane planeIn(const ViewingSpaceCull& s, const Plane& pm) {
  return s.planeFromObject * pm;
}
// (eq. 33) pi_c = (C V M)^{-T} pi_m.
inline Plane planeIn(const ClippingSpaceCull& s, const Plane& pm) {
  return s.planeFromObject * pm;
}

// The eye in each space.
inline glm::dvec4 eyeIn(const ObjectSpaceCull& s) {
  return s.eye;
}
inline glm::dvec4 eyeIn(const WorldSpaceCull& s) {
  return s.eye;
}
inline glm::dvec4 eyeIn(const ViewingSpaceCull&) {
  return kEyeInViewingSpace;
}
inline glm::dvec4 eyeIn(const ClippingSpaceCull& s) {
  return s.eye;
}

// (eq. 30) With the eye at the origin, pi_v . (0,0,0,1) is the plane's fourth component.
inline bool facesEyeAtOrigin(const Plane& viewPlane) {
  return viewPlane.w > 0.0;
}

// The per-triangle tests: back-facing unless pi . e > 0 in that space.
// (eq. 24) Modeling space: visible iff pi_m . M^{-1} e_w > 0.
inline bool backFacing(const ObjectSpaceCull& s, const Plane& pm) {
  return !facesEye(pm, s.eye);
}
// World space: the eq. 27 plane against (e_w, 1).
inline bool backFacing(const WorldSpaceCull& s, const Plane& pm) {
  return !facesEye(planeIn(s, pm), s.eye);
}
// Viewing space: the eq. 29 plane's fourth component (eq. 30).
inline bool backFacing(const ViewingSpaceCull& s, const Plane& pm) {
  return !facesEyeAtOrigin(planeIn(s, pm));
}
// Clipping space: the eq. 33 plane against the eye at infinity.
inline bool backFacing(const ClippingSpaceCull& s, const Plane& pm) {
  return !facesEye(planeIn(s, pm), s.eye);
}

// Ties: the eye on a triangle's plane to within rounding, where the sign of pi . e may differ
// between spaces. S is the largest sum_i |pi_i e_i| over the spaces (the size of the terms that
// cancel; in viewing and clipping space one term is non-zero, so modeling and world set S), and a
// triangle is a tie when |pi . e| <= kTieEpsilon * S in some space. kTieEpsilon is double eps
// (~2.2e-16) with a margin of ~4e6 for the condition numbers of instance, view and projection.
inline constexpr double kTieEpsilon = 1e-9;

struct EyeSide {
  double value = 0.0;  // pi . e: > 0 visible
  double scale = 0.0;  // sum_i |pi_i e_i|
};

template <typename Setup>
EyeSide eyeSide(const Setup& s, const Plane& pm) {
  const glm::dvec4 terms = planeIn(s, pm) * eyeIn(s);
  return {terms.x + terms.y + terms.z + terms.w,
          std::abs(terms.x) + std::abs(terms.y) + std::abs(terms.z) + std::abs(terms.w)};
}

// The tie rule above over one triangle's sides in every space.
template <std::size_t N>
bool isTie(const EyeSide (&sides)[N]) {
  double scale = 0.0, smallest = std::numeric_limits<double>::infinity();
  for (const EyeSide& side : sides) {
    scale = std::max(scale, side.scale);
    smallest = std::min(smallest, std::abs(side.value));
  }
  return smallest <= kTieEpsilon * scale;
}

}  // namespace covariant
