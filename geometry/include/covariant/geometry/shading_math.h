#pragma once

// The cosine arithmetic of each shading space, templated on the scalar so that tests run the very
// code the variants run, in float (the renderer's precision) and in double (to separate the maths
// from rounding). A "frame" is built once per surface point (normal and view vector) and then
// answers, per light, the two cosines of lighting.h's reflectance(): cos(n, l) and cos(n, h) with
// the Blinn half vector h. `l` is always the unit vector towards the light, unit in the frame's
// own norm. For the metallic-roughness BRDF (brdf.h) a frame also answers cos(n, v) and, in one
// call, cos(n, h) and cos(v, h) = |l + v| / 2.

#include <covariant/geometry/brdf.h>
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
  EuclideanFrame(const Vec3T<T>& normal, const Vec3T<T>& toEye)
      : n_(glm::normalize(normal)), v_(glm::normalize(toEye)) {}

  T cosine(const Vec3T<T>& l) const { return glm::dot(n_, l); }
  T halfCosine(const Vec3T<T>& l) const { return glm::dot(n_, glm::normalize(l + v_)); }
  T viewCosine() const { return glm::dot(n_, v_); }
  void halfCosines(const Vec3T<T>& l, T& cosNH, T& cosVH) const {
    const Vec3T<T> h = l + v_;
    const T length = glm::length(h);
    cosNH = glm::dot(n_, h) / length;
    cosVH = halfVectorCosine(length);
  }

 private:
  Vec3T<T> n_, v_;
};

// eq. 16 and 19: the world cosine computed in modeling space. n_w.l_w = n_m.l_m (eq. 15), and the
// norms come from the metric: |n_w|^2 = n_m^T G^{-1} n_m, |l_w|^2 = l_m^T G l_m. The half vector
// is l/|l|_G + v/|v|_G, normalised with G too.
template <typename T>
class RiemannianFrame {
 public:
  // nModel: the object-space normal (covector); toEyeModel: A^{-1}(eye - p_w), any length.
  RiemannianFrame(const Mat3T<T>& metric, const Mat3T<T>& inverseMetric, const Vec3T<T>& nModel,
                  const Vec3T<T>& toEyeModel)
      : metric_(metric),
        n_(nModel / std::sqrt(metricLengthSquared(inverseMetric, nModel))),
        v_(toEyeModel / std::sqrt(metricLengthSquared(metric, toEyeModel))) {}
  // Keeps a reference to the metric: copying it into every per-point frame made `model` 60%
  // slower (GCC 12). The metric must outlive the frame.
  RiemannianFrame(const Mat3T<T>&&, const Mat3T<T>&, const Vec3T<T>&, const Vec3T<T>&) = delete;

  T lengthSquared(const Vec3T<T>& d) const { return metricLengthSquared(metric_, d); }
  T cosine(const Vec3T<T>& l) const { return glm::dot(n_, l); }
  T halfCosine(const Vec3T<T>& l) const {
    const Vec3T<T> h = l + v_;
    return glm::dot(n_, h) / std::sqrt(lengthSquared(h));
  }
  // n_m.v_m: a covector on a vector, the world cosine without a metric (eq. 15).
  T viewCosine() const { return cosine(v_); }
  void halfCosines(const Vec3T<T>& l, T& cosNH, T& cosVH) const {
    const Vec3T<T> h = l + v_;
    const T length = std::sqrt(lengthSquared(h));  // |l + v|_G
    cosNH = cosine(h) / length;
    cosVH = halfVectorCosine(length);
  }

 private:
  const Mat3T<T>& metric_;  // per-instance data, outlives the per-point frame
  Vec3T<T> n_, v_;          // n_ has unit G^{-1} length, v_ unit G length
};

// eq. 21, the clipping-space form of Q = C V M: the covector (n_m, 0) maps by Q^{-T}, a direction
// (l_m, 0) by Q, and Q (l_m, 0) = C V (l_w, 0) since M (l_m, 0) = (l_w, 0). Their 4-component dot
// product is n_m.l_m = n_w.l_w; the normalisation still needs world norms, |A^{-T} n_m| and |l_w|.
template <typename T>
class ClipFrame {
 public:
  // normalClipFromObject: the first three columns of Q^{-T}; clipFromWorld: those of C V.
  ClipFrame(const Mat3x4T<T>& normalClipFromObject, const Mat3x4T<T>& clipFromWorld,
            const Vec3T<T>& nObject, const Vec3T<T>& nWorld, const Vec3T<T>& toEye)
      : clipFromWorld_(clipFromWorld),
        nClip_((normalClipFromObject * nObject) / glm::length(nWorld)),
        v_(glm::normalize(toEye)) {}
  // Keeps a reference to clipFromWorld, which must outlive the frame.
  ClipFrame(const Mat3x4T<T>&, const Mat3x4T<T>&&, const Vec3T<T>&, const Vec3T<T>&,
            const Vec3T<T>&) = delete;

  T cosine(const Vec3T<T>& l) const { return glm::dot(nClip_, clipFromWorld_ * l); }
  T halfCosine(const Vec3T<T>& l) const { return cosine(glm::normalize(l + v_)); }
  T viewCosine() const { return cosine(v_); }
  // The numerator n.h in clipping space, the world norm |l + v| for the rest.
  void halfCosines(const Vec3T<T>& l, T& cosNH, T& cosVH) const {
    const Vec3T<T> h = l + v_;
    const T length = glm::length(h);
    cosNH = cosine(h) / length;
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
