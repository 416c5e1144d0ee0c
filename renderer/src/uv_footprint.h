#pragma once

// The texture footprint of a primary ray's pixel (ray differentials for a pinhole camera, after
// Igehy, "Tracing Ray Differentials", SIGGRAPH 1999): the rays through the next pixel to the
// right and the next one down, met with the plane of the triangle the ray hit, give how the hit
// point and so its texture coordinates change from one pixel to the next.

#include <covariant/geometry/triangle_mesh.h>
#include <covariant/scenes/texture.h>

#include <glm/glm.hpp>

namespace covariant {

// Object space: the camera's eye and the directions of the neighbouring pixels' rays (of any
// length; an instance's affine map keeps where lines meet planes).
struct NeighbourRays {
  glm::dvec3 origin{0.0};
  glm::dvec3 right{0.0};
  glm::dvec3 below{0.0};
};

// How texture coordinate set `set` of triangle `primitive` changes from the hit point `p` (object
// space) to where the neighbouring rays meet the triangle's plane. Zero where a neighbour runs
// parallel to the plane or the triangle is degenerate.
UvFootprint uvFootprint(const TriangleMesh& mesh, std::uint32_t primitive, int set,
                        const glm::dvec3& p, const NeighbourRays& rays);

}  // namespace covariant
