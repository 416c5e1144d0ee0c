#pragma once

// The cosine arithmetic of each shading space, templated on the scalar so that tests run the very
// code the variants run, in float (the renderer's precision) and in double (to separate the maths
// from rounding). A "frame" is built once per surface point (normal and view vector) and then
// answers, per light, the two cosines of lighting.h's reflectance(): cos(n, l) and cos(n, h) with
// the Blinn half vector h. `l` is always the unit vector towards the light, unit in the frame's
// own norm. For the metallic-roughness BRDF (brdf.h) a frame also answers cos(n, v) and, in one
// call, cos(n, h), sin^2(n, h) (without cancellation: ggxDistribution) and cos(v, h) = |l + v| / 2.

#include <covariant/geometry/brdf.h>
#include <covariant/geometry/normal.h>
#include <covariant/geometry/normal_matrix.h>

#include <cmath>
#include <glm/glm.hpp>

namespace covariant {

// eq. 15 and 25: a world point into object space, A^{-1}(x - t), from A^{-1} and t.
template <typename T>
Vec3T<T> objectFromWorldPoint(const Mat3T<T>& objectFromWorld, const Vec3T<T>& translation,
                              const Vec3T<T>& pWorld) {
  return objectFromWorld * (pWorld - translation);
}

// eq. 18: the first fundamental matrix (metric) of object space, G = A^T A.
template <typename T>
Mat3T<T> firstFundamentalMatrix(const Mat3T<T>& A) {
  return glm::transpose(A) * A;
}

// The inverse metric G^{-1} = A^{-1} A^{-T}, from A^{-1}: the norm of covectors (eq. 17).
template <typename T>
Mat3T<T> inverseFirstFundamentalMatrix(const Mat3T<T>& objectFromWorld) {
  return objectFromWorld * glm::transpose(objectFromWorld);
}

// eq. 17: the length of an object-space vector measured in world space, sqrt(v^T G v) (and with
// G^{-1}, the world length of a modeling-space covector).
template <typename T>
T metricLengthSquared(const Mat3T<T>& metric, const Vec3T<T>& v) {
  return glm::dot(v, metric * v);
}

// eq. 14: shading with Euclidean norms, cos = n.l / (|n| |l|). Correct in world space (the
// reference, and `adjoint`/`tangent` with their own world normals); `model-euclidean` applies it
// to modeling-space vectors, which is the error of ignoring the metric.
template <typename T>
class EuclideanFrame {
 public:
  EuclideanFrame(const Normal3<T>& normal, const Vec3T<T>& toEye)
      : n_(normalize(normal)), v_(glm::normalize(toEye)) {}

  T cosine(const Vec3T<T>& l) const { return dot(n_, l); }
  T halfCosine(const Vec3T<T>& l) const { return dot(n_, glm::normalize(l + v_)); }
  T viewCosine() const { return dot(n_, v_); }
  // sin^2(n, h) from the chord |n - h| of the unit vectors, in T: world space's float.
  void halfCosines(const Vec3T<T>& l, T& cosNH, T& sin2NH, T& cosVH) const {
    const Vec3T<T> h = l + v_;
    const T length = glm::length(h);
    const Vec3T<T> chord = n_.asVector() - h / length;
    cosNH = dot(n_, h) / length;
    sin2NH = sineSquaredFromChord(glm::dot(chord, chord));
    cosVH = halfVectorCosine(length);
  }

 private:
  Normal3<T> n_;
  Vec3T<T> v_;
};

// eq. 18 factored: the upper-triangular R with positive diagonal and R^T R = G = A^T A (the
// Cholesky factor of the metric), computed from A itself as the R of A = QR, by Gram-Schmidt
// with a second orthogonalisation pass. Forming G first would square cond(A) before the
// factorisation starts; from A, R is as accurate as A (docs/design.md, "Shading spaces"). R
// depends on G alone: |R v| = |A v| = sqrt(v^T G v) is the world length of an object-space vector,
// with no world vector formed.
template <typename T>
Mat3T<T> metricFactor(const Mat3T<T>& A) {
  Mat3T<T> R(T(0));
  Vec3T<T> q[3];
  for (int j = 0; j < 3; ++j) {
    Vec3T<T> v = A[j];
    for (int pass = 0; pass < 2; ++pass)
      for (int i = 0; i < j; ++i) {
        const T r = glm::dot(q[i], v);
        v -= r * q[i];
        R[j][i] += r;
      }
    R[j][j] = glm::length(v);
    q[j] = v / R[j][j];
  }
  return R;
}

// eq. 16 and 19: the world cosine computed in modeling space. n_w.l_w = n_m.l_m (eq. 15), and the
// norms come from the metric through its factor R (G = R^T R): |l_w| = |R l_m|, |n_w| =
// |R^{-T} n_m|. The half vector is l/|l|_G + v/|v|_G, normalised with G too. Through R rather than
// G, a length costs float eps cond(A) instead of eps cond(A)^2.
template <typename T>
class RiemannianFrame {
 public:
  // factor: R of metricFactor; inverseFactorT: R^{-T}; nModel: the object-space normal
  // (covector); toEyeModel: A^{-1}(eye - p_w), any length.
  RiemannianFrame(const Mat3T<T>& factor, const Mat3T<T>& inverseFactorT, const Normal3<T>& nModel,
                  const Vec3T<T>& toEyeModel)
      : factor_(factor),
        n_(nModel / length(mapNormal(inverseFactorT, nModel))),
        v_(toEyeModel / glm::length(factor * toEyeModel)) {}
  // Keeps a reference to the factor: copying it into every per-point frame made `model` 60%
  // slower (GCC 12). The factor must outlive the frame.
  RiemannianFrame(const Mat3T<T>&&, const Mat3T<T>&, const Normal3<T>&, const Vec3T<T>&) = delete;

  // d^T G d = |R d|^2: the squared world length of the object-space vector d.
  T lengthSquared(const Vec3T<T>& d) const {
    const Vec3T<T> r = factor_ * d;
    return glm::dot(r, r);
  }
  T cosine(const Vec3T<T>& l) const { return dot(n_, l); }
  T halfCosine(const Vec3T<T>& l) const {
    const Vec3T<T> h = l + v_;
    return dot(n_, h) / std::sqrt(lengthSquared(h));
  }
  // n_m.v_m: a covector on a vector, the world cosine without a metric (eq. 15).
  T viewCosine() const { return cosine(v_); }
  // sin^2(n, h) from the cosine: n is a covector, h a vector, and `model` computes in double.
  void halfCosines(const Vec3T<T>& l, T& cosNH, T& sin2NH, T& cosVH) const {
    const Vec3T<T> h = l + v_;
    const T length = std::sqrt(lengthSquared(h));  // |l + v|_G
    cosNH = cosine(h) / length;
    sin2NH = sineSquaredFromCosine(cosNH);
    cosVH = halfVectorCosine(length);
  }

 private:
  const Mat3T<T>& factor_;  // R, per-instance data, outlives the per-point frame
  Normal3<T> n_;            // unit G^{-1} length
  Vec3T<T> v_;              // unit G length
};

// eq. 21, the clipping-space form of Q = C V M: the covector (n_m, 0) maps by Q^{-T}, a direction
// (l_m, 0) by Q, and Q (l_m, 0) = C V (l_w, 0) since M (l_m, 0) = (l_w, 0). Their 4-component dot
// product is n_m.l_m = n_w.l_w; the normalisation still needs world norms, |A^{-T} n_m| and |l_w|.
template <typename T>
class ClipFrame {
 public:
  // normalClipFromObject: the first three columns of Q^{-T}; clipFromWorld: those of C V.
  ClipFrame(const Mat3x4T<T>& normalClipFromObject, const Mat3x4T<T>& clipFromWorld,
            const Normal3<T>& nObject, const Normal3<T>& nWorld, const Vec3T<T>& toEye)
      : clipFromWorld_(clipFromWorld),
        nClip_(mapNormal(normalClipFromObject, nObject) / length(nWorld)),
        v_(glm::normalize(toEye)) {}
  // Keeps a reference to clipFromWorld, which must outlive the frame.
  ClipFrame(const Mat3x4T<T>&, const Mat3x4T<T>&&, const Normal3<T>&, const Normal3<T>&,
            const Vec3T<T>&) = delete;

  T cosine(const Vec3T<T>& l) const { return glm::dot(nClip_, clipFromWorld_ * l); }
  T halfCosine(const Vec3T<T>& l) const { return cosine(glm::normalize(l + v_)); }
  T viewCosine() const { return cosine(v_); }
  // Q^{-T} (n_m, 0) / |n_w|: the unit normal's covector in clipping space (sampling_frame.h).
  const Vec4T<T>& normal() const { return nClip_; }
  // The numerator n.h in clipping space, the world norm |l + v| for the rest; sin^2(n, h) from
  // the cosine (computed in double).
  void halfCosines(const Vec3T<T>& l, T& cosNH, T& sin2NH, T& cosVH) const {
    const Vec3T<T> h = l + v_;
    const T length = glm::length(h);
    cosNH = cosine(h) / length;
    sin2NH = sineSquaredFromCosine(cosNH);
    cosVH = halfVectorCosine(length);
  }

 private:
  const Mat3x4T<T>& clipFromWorld_;  // outlives the per-point frame
  Vec4T<T> nClip_;                   // Q^{-T} (n_m, 0) / |n_w|
  Vec3T<T> v_;                       // unit towards the eye, world
};

// The first three columns of Q^{-T} for Q = (C V) M, from the double-precision matrices.
inline Mat3x4T<double> normalClipFromObject(const Mat4T<double>& clipFromWorld,
                                            const Mat4T<double>& worldFromObject) {
  const Mat4T<double> q = glm::transpose(glm::inverse(clipFromWorld * worldFromObject));
  return Mat3x4T<double>(q[0], q[1], q[2]);
}

}  // namespace covariant
