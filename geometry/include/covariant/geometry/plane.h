#pragma once

#include <covariant/geometry/triangle_mesh.h>

#include <cstddef>
#include <glm/glm.hpp>

namespace covariant {

// A plane as a covector pi = (n, -n . p0): pi . (p, 1) = 0 on the plane, > 0 on the side n
// points to. Points are homogeneous (p, 1); points at infinity are (d, 0).
using Plane = glm::dvec4;

// The plane of triangle (p0, p1, p2) with n = (p1 - p0) x (p2 - p0).
Plane planeOfTriangle(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2);

// The plane of a mesh's triangle, from its float positions taken to double.
Plane planeOfTriangle(const TriangleMesh& mesh, std::size_t triangle);

// Visible (front-facing) iff pi . e > 0 for the eye e in the same space as pi.
inline bool facesEye(const Plane& plane, const glm::dvec4& eye) {
  return glm::dot(plane, eye) > 0.0;
}

}  // namespace covariant
