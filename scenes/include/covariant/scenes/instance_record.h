#pragma once

#include <covariant/geometry/affine.h>
#include <cstdint>
#include <glm/glm.hpp>

namespace covariant {

// One leaf instance as the renderer keeps it: 96 bytes, everything a hit needs and nothing it
// would have to compute per hit. A^{-1} comes from A in double once (A^T for a rigid A, eq. 13);
// the normal matrix A^{-T} is its transpose, so it is not stored.
struct alignas(16) InstanceRecord {
  glm::mat3 worldFromObject{1.f};  // A
  glm::mat3 objectFromWorld{1.f};  // A^{-1}
  glm::vec3 translation{0.f};      // t
  std::uint32_t prototype = 0;
  std::uint32_t material = 0;

  // A^{-T}, the normal matrix: the covector map (normalWorldFromObject applies it).
  glm::mat3 normalMatrix() const { return glm::transpose(objectFromWorld); }
  // The stored matrix in double: what every double-precision consumer starts from.
  Affine affine() const { return Affine{glm::dmat3(worldFromObject), glm::dvec3(translation)}; }
};
static_assert(sizeof(InstanceRecord) == 96, "the record layout is part of the memory budget");

InstanceRecord makeInstanceRecord(std::uint32_t prototype, std::uint32_t material,
                                  const Affine& worldFromObject);

// n_w = A^{-T} n_m, normalised: as a row vector, n_m^T A^{-1}.
inline glm::vec3 normalWorldFromObject(const InstanceRecord& m, const glm::vec3& nObject) {
  return glm::normalize(nObject * m.objectFromWorld);
}

}  // namespace covariant
