#pragma once

#include <covariant/geometry/triangle_mesh.h>
#include <string>

namespace covariant {

struct ObjReadResult {
  TriangleMesh mesh;
  std::size_t skippedDegenerate = 0;  // zero-area triangles dropped
};

// Reads a Wavefront OBJ through tinyobjloader; polygons are triangulated, every shape is merged
// into one mesh, and vertex normals are kept when every face corner has one. Throws InputError
// naming the file (and the line where tinyobjloader says it) for missing or unreadable files,
// indices out of range, or a mesh with no triangles.
ObjReadResult readObj(const std::string& path);

}  // namespace covariant
