#pragma once

#include <covariant/geometry/affine.h>
#include <covariant/geometry/transform_class.h>
#include <glm/glm.hpp>
#include <vector>

namespace covariant {

struct Scene;

// Everything the per-hit code needs from one instance's worldFromObject, computed once at build
// time in double precision and stored in float, so that no hit ever inverts a matrix. Shading
// variants that need more (the metric G = A^T A, say) derive it in their own setup.
struct alignas(16) InstanceTransforms {
  glm::mat3 worldFromObject;        // A
  glm::mat3 objectFromWorld;        // A^{-1}
  glm::mat3 normalWorldFromObject;  // A^{-T}
  glm::vec3 translation;            // t
  float detSign;                    // sign(det A): -1 for mirrors
  TransformClass transformClass;
};

InstanceTransforms makeInstanceTransforms(const Affine& worldFromObject);

std::vector<InstanceTransforms> makeInstanceTransforms(const Scene& scene);

// n_w = A^{-T} n_m: an object-space normal (covector) to world space, normalised.
inline glm::vec3 normalWorldFromObject(const InstanceTransforms& m, const glm::vec3& nObject) {
  return glm::normalize(m.normalWorldFromObject * nObject);
}

}  // namespace covariant
