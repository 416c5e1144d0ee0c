#pragma once

// The sampling frame of a surface point, one function per equation (docs/design.md, "Every
// bounce in every space"): the orthonormal frame (t, b, n) that a BRDF sample's local direction
// (z along n, brdf_sampling.h) is laid out in. It is Duff et al.'s branchless basis ("Building
// an Orthonormal Basis, Revisited", JCGT 2017) against fixed world axes, written with nothing but
// the normal's coordinates on them and the axes themselves (eq. 34), so that any space holding the
// world axes as its own vectors builds the image of the world frame under its map: modeling space
// with the metric G = A^T A (eq. 35), clipping space with C V (eq. 36). No cross product: a
// mirror (det A < 0) needs no sign, since each frame vector is a combination of axes and the
// normal, which the map carries over as they are.

#include <covariant/geometry/normal.h>
#include <covariant/geometry/normal_matrix.h>

#include <cmath>
#include <glm/glm.hpp>

namespace covariant {

// A frame (t, b, n) as vectors of some space (3 components, or 4 in clipping space), and how
// close its normal came to the plane n.f_z = 0 where the basis flips (|n.f_z|, Duff's sign):
// samples drawn with a normal that close to the seam may fork between spaces.
template <typename Vector>
struct SamplingFrame {
  Vector t, b, n;
  double seam = 0.0;
};

// eq. 34: Duff's basis from the unit normal's coordinates c = (n.f_x, n.f_y, n.f_z) on the world
// axes f_i it is built against, the normal n and the axes f_i as vectors of the space: with
// s = sign(c_z) and a = -1 / (s + c_z), t = f_x + s a c_x (n + s f_z) and
// b = s f_y + a c_y (n + s f_z). In world space (f_i the axes, c their dot products with n) these
// are Duff's formulas in the frame of the f_i; the frame is orthonormal and right-handed there.
template <typename T, typename Vector>
SamplingFrame<Vector> samplingFrame(const Vec3T<T>& c, const Vector& n, const Vector& fx,
                                    const Vector& fy, const Vector& fz) {
  const T s = std::copysign(T(1), c.z);
  const T a = T(-1) / (s + c.z);
  const Vector m = n + s * fz;
  return {fx + (s * a * c.x) * m, s * fy + (a * c.y) * m, n, double(std::abs(c.z))};
}

// The world axes f_i the sampling frame is built against, as columns: the rotation of the
// quaternion (4, 3, 2, 4) / sqrt(45), entries in 45ths, whose third axis f_z = (40, -8, 19) / 45 is
// at least 0.167 from perpendicular to every axis-aligned, 45-degree and cube-diagonal normal.
// Duff's basis turns over where n.f_z changes sign: against e_z that seam held every normal of a
// floor or a wall, whose n_z is 0 up to the rounding of each space, and paths forked there
// between spaces.
template <typename T>
Mat3T<T> samplingAxes() {
  return Mat3T<T>(Vec3T<T>(5, 44, 8), Vec3T<T>(-20, -5, 40), Vec3T<T>(40, -8, 19)) / T(45);
}

// eq. 34 in a Euclidean space whose axes f_i are the columns of `axes`, for a unit n: c_i = n.f_i.
template <typename T>
SamplingFrame<Vec3T<T>> euclideanSamplingFrame(const Mat3T<T>& axes, const Vec3T<T>& n) {
  return samplingFrame(glm::transpose(axes) * n, n, axes[0], axes[1], axes[2]);
}

// The world frame of a unit world normal: eq. 34 with the axes f_i, the one every world-space
// variant (and the shared light techniques) draw their directions in.
template <typename T>
SamplingFrame<Vec3T<T>> worldSamplingFrame(const Vec3T<T>& n) {
  return euclideanSamplingFrame(samplingAxes<T>(), n);
}

// The world frame's t and b, for callers that hold only these.
template <typename T>
void orthonormalBasis(const Vec3T<T>& n, Vec3T<T>& t, Vec3T<T>& b) {
  const SamplingFrame<Vec3T<T>> frame = worldSamplingFrame(n);
  t = frame.t;
  b = frame.b;
}

// A local direction d (z along n) as a vector of the frame's space: d.x t + d.y b + d.z n. Linear
// in the frame, so a map of the frame's space maps it with the frame.
template <typename T, typename Vector>
Vector fromSamplingFrame(const SamplingFrame<Vector>& frame, const Vec3T<T>& d) {
  return d.x * frame.t + d.y * frame.b + d.z * frame.n;
}

// A vector's coordinates in a frame of a Euclidean space (world space): its dot products with
// t, b, n.
template <typename T>
Vec3T<T> toEuclideanSamplingFrame(const SamplingFrame<Vec3T<T>>& frame, const Vec3T<T>& v) {
  return {glm::dot(v, frame.t), glm::dot(v, frame.b), glm::dot(v, frame.n)};
}

// eq. 35: the world frame built in modeling space through the metric G = R^T R (metricFactor,
// shading_math.h), for the normal covector nu: the world axes moved in as E_i = A^{-1} f_i; the
// normal's coordinates c_i = <n, E_i>_G = nu(E_i) / |nu|_{G^{-1}}, a covector on a vector (eq. 15)
// over the metric's norm |R^{-T} nu|; and the normal as the vector G^{-1} nu / |nu|_{G^{-1}} (unit
// in G), formed as sum_i c_i E_i = A^{-1} (A^{-T} nu) / |nu|_{G^{-1}}, G^{-1} applied as its two
// factors: R^{-1} R^{-T} would cost eps cond(A)^2. A is an isometry from (R^3, G) onto world
// space that maps E_i to f_i and that vector to n_w, so A maps this frame onto
// worldSamplingFrame(n_w), vector by vector (up to rounding).
template <typename T>
SamplingFrame<Vec3T<T>> metricSamplingFrame(const Mat3T<T>& inverseFactorT,
                                            const Mat3T<T>& objectFromWorld, const Normal3<T>& nu) {
  const Mat3T<T> f = samplingAxes<T>(), axes = objectFromWorld * f;
  const T norm = length(mapNormal(inverseFactorT, nu));  // |nu|_{G^{-1}}
  const Vec3T<T> c = glm::transpose(axes) * nu.asVector() / norm;
  return samplingFrame(c, axes * c, axes[0], axes[1], axes[2]);
}

// The G inner product <u, v>_G = (R u).(R v), for a frame of metricSamplingFrame.
template <typename T>
T metricDot(const Mat3T<T>& factor, const Vec3T<T>& u, const Vec3T<T>& v) {
  return glm::dot(factor * u, factor * v);
}

// A modeling-space vector's coordinates in the metric frame: its G inner products with t, b, n
// (the frame is G-orthonormal), the world vector's coordinates in the world frame.
template <typename T>
Vec3T<T> toMetricSamplingFrame(const Mat3T<T>& factor, const SamplingFrame<Vec3T<T>>& frame,
                               const Vec3T<T>& v) {
  return {metricDot(factor, v, frame.t), metricDot(factor, v, frame.b),
          metricDot(factor, v, frame.n)};
}

// eq. 36: the world frame in clipping space, for the clip normal covector N = Q^{-T} (n_m, 0) /
// |n_w| (unit in world, as ClipFrame holds it) and M = C V. Clipping space has no metric, but
// its directions are M (x, 0), with the world axes E_i = M (f_i, 0) among them, and its covectors
// of directions are M^{-T} (c, 0), the axes' covectors eps_i = M^{-T} (f_i, 0) among them. The
// normal's coordinates are N.E_i (eq. 21), the normal as a direction sum_i (N.E_i) E_i; the frame
// is eq. 34 in these vectors, and `dual` the same in the covectors (N for the normal, eps_i for
// the axes): dual.t is the covector of t, whose pairing with a clip direction M (x, 0) is t_w.x.
// M^{-1} maps the frame onto the world frame.
template <typename T>
struct ClipSamplingFrame {
  SamplingFrame<Vec4T<T>> frame;  // directions
  SamplingFrame<Vec4T<T>> dual;   // covectors
};

template <typename T>
ClipSamplingFrame<T> clipSamplingFrame(const Mat3x4T<T>& clipFromWorld,
                                       const Mat4T<T>& worldFromClip, const Vec4T<T>& nClip) {
  const Mat3T<T> f = samplingAxes<T>();
  const Mat3x4T<T> axes = clipFromWorld * f;  // M (f_i, 0)
  const Mat4T<T> dualOf = glm::transpose(worldFromClip);
  Vec4T<T> duals[3];
  for (int i = 0; i < 3; ++i) duals[i] = dualOf * Vec4T<T>(f[i], T(0));  // M^{-T} (f_i, 0)
  const Vec3T<T> c(glm::dot(nClip, axes[0]), glm::dot(nClip, axes[1]), glm::dot(nClip, axes[2]));
  return {samplingFrame(c, axes * c, axes[0], axes[1], axes[2]),
          samplingFrame(c, nClip, duals[0], duals[1], duals[2])};
}

// A clip direction's coordinates in the clip frame: the dual covectors on it.
template <typename T>
Vec3T<T> toClipSamplingFrame(const ClipSamplingFrame<T>& frame, const Vec4T<T>& v) {
  return {glm::dot(frame.dual.t, v), glm::dot(frame.dual.b, v), glm::dot(frame.dual.n, v)};
}

}  // namespace covariant
