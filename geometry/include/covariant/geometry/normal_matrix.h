#pragma once

#include <glm/glm.hpp>

namespace covariant {

// Every way this project has of getting normalWorldFromObject from the linear part A of
// worldFromObject. Normals are covectors: they map by A^{-T}, never by A (unless A is rigid).

// A^{-T} through GLM's general 3x3 inverse.
glm::dmat3 inverseTranspose(const glm::dmat3& A);

// The 4x4 route of the derivation: (M^{-1})^T, upper-left 3x3. Kept for benchmarks and tests.
glm::dmat3 inverseTransposeVia4x4(const glm::dmat4& M);

// cof(A) = det(A) A^{-T}; columns a1 x a2, a2 x a0, a0 x a1. No division.
glm::dmat3 cofactor(const glm::dmat3& A);

// sign(det A) cof(A): maps outward normals to outward normals, up to length (normalise after).
glm::dmat3 orientedCofactor(const glm::dmat3& A);

// Float versions for the per-frame / benchmark paths.
glm::mat3 cofactor(const glm::mat3& A);
glm::mat3 orientedCofactor(const glm::mat3& A);

}  // namespace covariant
