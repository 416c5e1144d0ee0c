#pragma once

#include <covariant/geometry/triangle_mesh.h>
#include <cstdint>
#include <string>

namespace covariant {

struct ObjReadResult {
  TriangleMesh mesh;
  std::size_t skippedDegenerate = 0;  // zero-area triangles dropped
};

// Reads a Wavefront OBJ through tinyobjloader; polygons are triangulated, every shape is merged
// into one mesh, and vertex normals are kept when every face corner has one. Throws InputError
// naming the file for missing or unreadable files and a mesh with no triangles, and FILE:LINE:COL
// for malformed statements: indices that are zero, out of range or not integers, coordinates
// that are not finite single-precision numbers, faces of more than 255 corners. A file of more
// than maxBytes is a ResourceError (input_file.h).
ObjReadResult readObj(const std::string& path, std::uint64_t maxBytes = std::uint64_t{1} << 32);

// Same, from text already in memory; `path` names it in messages.
ObjReadResult readObjFromString(const std::string& text, const std::string& path);

}  // namespace covariant
