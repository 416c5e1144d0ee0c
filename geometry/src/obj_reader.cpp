#include <covariant/geometry/obj_reader.h>

#include <covariant/geometry/input_error.h>

#include <tiny_obj_loader.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>

namespace covariant {

namespace {

// Line numbers of the faces tinyobjloader keeps, in file order; it keeps faces in that order
// but does not say where each came from. Mirrors its reader: lines end at "\n", "\r" or "\r\n",
// a face is `f` then a blank, and faces with fewer than three corners are dropped.
std::vector<std::size_t> faceLines(const std::string& text) {
  std::vector<std::size_t> lines;
  std::size_t number = 1;
  for (std::size_t begin = 0; begin < text.size(); ++number) {
    std::size_t end = text.find_first_of("\r\n", begin);
    if (end == std::string::npos) end = text.size();
    std::size_t i = text.find_first_not_of(" \t", begin);
    if (i < end && text[i] == 'f' && i + 1 < end && (text[i + 1] == ' ' || text[i + 1] == '\t')) {
      std::size_t corners = 0;
      for (i += 1; i < end;) {
        i = text.find_first_not_of(" \t", i);
        if (i >= end) break;
        ++corners;
        i = text.find_first_of(" \t\r\n", i);
      }
      if (corners >= 3) lines.push_back(number);
    }
    begin = end + (text.compare(end, 2, "\r\n") == 0 ? 2 : 1);
  }
  return lines;
}

std::string readWholeFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be read (permission denied?)");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, "read failed");
  return text.str();
}

}  // namespace

ObjReadResult readObj(const std::string& path) {
  const std::string text = readWholeFile(path);
  tinyobj::ObjReaderConfig config;
  config.triangulate = false;  // fan-triangulated below, keeping face order for messages
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  // Materials are not used; an empty MTL text keeps tinyobjloader from opening other files.
  if (!reader.ParseFromString(text, "", config)) {
    std::string message = reader.Error();
    while (!message.empty() && (message.back() == '\n' || message.back() == '\r'))
      message.pop_back();
    throw InputError(path, "invalid OBJ: " + message);
  }
  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  const long positionCount = static_cast<long>(attrib.vertices.size() / 3);
  const long normalCount = static_cast<long>(attrib.normals.size() / 3);
  const std::vector<std::size_t> lines = faceLines(text);

  bool allCornersHaveNormals = true;
  for (const auto& shape : reader.GetShapes())
    for (const auto& index : shape.mesh.indices) allCornersHaveNormals &= index.normal_index >= 0;

  ObjReadResult result;
  TriangleMesh& mesh = result.mesh;
  std::unordered_map<std::uint64_t, unsigned> corners;  // (position, normal) -> vertex
  std::size_t faceOrdinal = 0;
  for (const auto& shape : reader.GetShapes()) {
    std::size_t offset = 0;
    for (const unsigned char arity : shape.mesh.num_face_vertices) {
      const std::string where =
          faceOrdinal < lines.size() ? path + ":" + std::to_string(lines[faceOrdinal]) : path;
      ++faceOrdinal;
      std::vector<unsigned> face;
      for (unsigned k = 0; k < arity; ++k) {
        const tinyobj::index_t& index = shape.mesh.indices[offset + k];
        if (index.vertex_index < 0 || index.vertex_index >= positionCount)
          throw InputError(where, "vertex index out of range (the file has " +
                                      std::to_string(positionCount) + " vertices)");
        if (allCornersHaveNormals && index.normal_index >= normalCount)
          throw InputError(where, "normal index out of range (the file has " +
                                      std::to_string(normalCount) + " normals)");
        const long n = allCornersHaveNormals ? index.normal_index : -1;
        const std::uint64_t key =
            (static_cast<std::uint64_t>(index.vertex_index) << 32) | static_cast<std::uint32_t>(n);
        auto [it, inserted] = corners.emplace(key, static_cast<unsigned>(mesh.positions.size()));
        if (inserted) {
          const float* p = &attrib.vertices[3 * static_cast<std::size_t>(index.vertex_index)];
          mesh.positions.emplace_back(p[0], p[1], p[2]);
          if (n >= 0) {
            const float* q = &attrib.normals[3 * static_cast<std::size_t>(n)];
            mesh.normals.emplace_back(q[0], q[1], q[2]);
          }
        }
        face.push_back(it->second);
      }
      offset += arity;
      for (unsigned k = 1; k + 1 < face.size(); ++k)
        mesh.triangles.emplace_back(face[0], face[k], face[k + 1]);
    }
  }
  for (const glm::vec3& p : mesh.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw InputError(path, "vertex position is not finite");
  result.skippedDegenerate = removeDegenerateTriangles(mesh);
  if (mesh.triangles.empty())
    throw InputError(path,
                     result.skippedDegenerate ? "every triangle has zero area" : "no triangles");
  return result;
}

}  // namespace covariant
