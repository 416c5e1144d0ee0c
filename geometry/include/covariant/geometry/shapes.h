#pragma once

#include <covariant/geometry/triangle_mesh.h>
#include <array>

namespace covariant {

// Built-in shapes of the scene file. All are generated in double precision and stored as float.

// Corners at +-1 on every axis, 12 triangles, counter-clockwise seen from outside, no vertex
// normals (flat shading); four vertices per face, with texture coordinates 0..1 across it.
TriangleMesh makeCube();

// Radius 1 at the origin; `around` segments in longitude (>= 3), `down` in latitude (>= 2);
// smooth vertex normals equal to the positions. With `texcoords`, texture coordinates
// u = atan2(-z, x) / 2pi (in [0, 1], the seam at +x twice) and v = acos(y) / pi (0 at the top
// pole), so that an image reads unmirrored from outside; the seam and the poles get vertices of
// their own for it (the same triangles at the same positions).
TriangleMesh makeSphere(int around, int down, bool texcoords = false);

// The square [-1,1]^2 in the xz-plane at y = 0, facing +y, two triangles, no vertex normals;
// texture coordinates u = (x + 1) / 2, v = (z + 1) / 2.
TriangleMesh makePlane();

// A bicubic Bezier patch from 16 control points (row-major: controlPoints[4 * i + j] is P_ij, i
// along u, j along v), tessellated into `resolution` x `resolution` quads. Vertex normals are the
// gradient route dp/du x dp/dv, oriented so that the triangles' winding agrees with them;
// texture coordinates are the parameters (u, v).
TriangleMesh makeBezierPatch(const std::array<glm::dvec3, 16>& controlPoints, int resolution);

// A gently curved default patch over [-1,1]^2 in the xz-plane, bulging towards +y.
std::array<glm::dvec3, 16> defaultBezierControlPoints();

}  // namespace covariant
