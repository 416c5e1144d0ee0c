#pragma once

// Writes small glTF 2.0 files for tests: a JSON document and one binary buffer, emitted as a
// .gltf with the buffer embedded as a base64 data URI (or referencing a .bin file), or as a .glb
// (12-byte header, JSON chunk, BIN chunk). Tests corrupt the parts they need to.

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <glm/glm.hpp>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace covariant::test {

constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123,
              kUnsignedInt = 5125, kFloat = 5126;

inline std::string base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16 |
                            std::uint32_t(std::uint8_t(bytes[i + 1])) << 8 |
                            std::uint8_t(bytes[i + 2]);
    for (int k = 3; k >= 0; --k) out += kAlphabet[(v >> (6 * k)) & 63];
  }
  if (i + 1 == bytes.size()) {
    const std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16 |
                            std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

inline void appendU32(std::string& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out += char((v >> (8 * k)) & 0xFF);
}

// A GLB container around the given chunks, padded as the spec says (JSON with spaces, BIN with
// zeros); an empty `bin` omits the BIN chunk.
inline std::string glbContainer(std::string json, std::string bin) {
  while (json.size() % 4) json += ' ';
  while (bin.size() % 4) bin += '\0';
  std::string out = "glTF";
  appendU32(out, 2);
  appendU32(out, std::uint32_t(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size())));
  appendU32(out, std::uint32_t(json.size()));
  appendU32(out, 0x4E4F534A);
  out += json;
  if (!bin.empty()) {
    appendU32(out, std::uint32_t(bin.size()));
    appendU32(out, 0x004E4942);
    out += bin;
  }
  return out;
}

template <typename T>
std::string bytesOf(const std::vector<T>& values) {
  std::string out(values.size() * sizeof(T), '\0');
  if (!values.empty()) std::memcpy(out.data(), values.data(), out.size());
  return out;
}

struct GltfWriter {
  nlohmann::json doc = {{"asset", {{"version", "2.0"}}}};
  std::string bin;

  int push(const char* array, nlohmann::json value) {
    doc[array].push_back(std::move(value));
    return int(doc[array].size() - 1);
  }

  // The bytes as a new buffer view (4-byte aligned in the buffer).
  int addView(const std::string& bytes, int stride = 0) {
    while (bin.size() % 4) bin += '\0';
    nlohmann::json view = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}};
    if (stride) view["byteStride"] = stride;
    bin += bytes;
    return push("bufferViews", view);
  }

  int addAccessor(int view, int componentType, std::size_t count, const char* type,
                  std::size_t byteOffset = 0) {
    nlohmann::json accessor = {{"componentType", componentType}, {"count", count}, {"type", type}};
    if (view >= 0) accessor["bufferView"] = view;
    if (byteOffset) accessor["byteOffset"] = byteOffset;
    return push("accessors", accessor);
  }

  int addVec3(const std::vector<glm::vec3>& v) {
    return addAccessor(addView(bytesOf(v)), kFloat, v.size(), "VEC3");
  }
  // Positions with the min and max glTF requires of them.
  int addPositions(const std::vector<glm::vec3>& v) {
    const int accessor = addVec3(v);
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const glm::vec3& p : v) lo = glm::min(lo, p), hi = glm::max(hi, p);
    if (!v.empty()) {
      doc["accessors"][accessor]["min"] = {lo.x, lo.y, lo.z};
      doc["accessors"][accessor]["max"] = {hi.x, hi.y, hi.z};
    }
    return accessor;
  }
  int addVec2(const std::vector<glm::vec2>& v) {
    return addAccessor(addView(bytesOf(v)), kFloat, v.size(), "VEC2");
  }
  int addVec4(const std::vector<glm::vec4>& v) {
    return addAccessor(addView(bytesOf(v)), kFloat, v.size(), "VEC4");
  }
  int addIndices(const std::vector<std::uint16_t>& v) {
    return addAccessor(addView(bytesOf(v)), kUnsignedShort, v.size(), "SCALAR");
  }

  int addMaterial(const glm::vec4& color, const std::string& name = "") {
    nlohmann::json material = {
        {"pbrMetallicRoughness", {{"baseColorFactor", {color.r, color.g, color.b, color.a}}}}};
    if (!name.empty()) material["name"] = name;
    return push("materials", material);
  }

  // One triangle-list primitive; `indices` empty: non-indexed; `normals` empty: flat.
  nlohmann::json primitive(const std::vector<glm::vec3>& positions,
                           const std::vector<std::uint16_t>& indices,
                           const std::vector<glm::vec3>& normals = {}, int material = -1) {
    nlohmann::json p = {{"attributes", {{"POSITION", addPositions(positions)}}}};
    if (!normals.empty()) p["attributes"]["NORMAL"] = addVec3(normals);
    if (!indices.empty()) p["indices"] = addIndices(indices);
    if (material >= 0) p["material"] = material;
    return p;
  }

  int addMesh(std::vector<nlohmann::json> primitives, const std::string& name = "") {
    nlohmann::json mesh = {{"primitives", primitives}};
    if (!name.empty()) mesh["name"] = name;
    return push("meshes", mesh);
  }

  int addNode(nlohmann::json node) { return push("nodes", std::move(node)); }

  void setScene(const std::vector<int>& roots) {
    doc["scenes"] = nlohmann::json::array({{{"nodes", roots}}});
    doc["scene"] = 0;
  }

  nlohmann::json withBuffer(const nlohmann::json& uri) const {
    nlohmann::json out = doc;
    if (!bin.empty()) {
      nlohmann::json buffer = {{"byteLength", bin.size()}};
      if (!uri.is_null()) buffer["uri"] = uri;
      out["buffers"] = nlohmann::json::array({buffer});
    }
    return out;
  }

  std::string gltf() const {
    return withBuffer("data:application/octet-stream;base64," + base64(bin)).dump(1);
  }
  std::string gltfWithExternalBuffer(const std::string& uri) const {
    return withBuffer(uri).dump(1);
  }
  std::string glb() const { return glbContainer(withBuffer(nullptr).dump(), bin); }
};

// A cube with corners at +-1, 24 vertices with face normals, wound counter-clockwise from outside.
struct CubeData {
  std::vector<glm::vec3> positions, normals;
  std::vector<std::uint16_t> indices;
};

inline CubeData cubeData() {
  CubeData cube;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2) {
      glm::vec3 n(0.f);
      n[axis] = float(sign);
      glm::vec3 u(0.f), v(0.f);
      u[(axis + 1) % 3] = 1.f;
      v[(axis + 2) % 3] = 1.f;
      if (sign < 0) std::swap(u, v);  // keeps u x v = n
      const auto base = std::uint16_t(cube.positions.size());
      const float corners[4][2] = {{-1.f, -1.f}, {1.f, -1.f}, {1.f, 1.f}, {-1.f, 1.f}};
      for (const auto& c : corners) {
        cube.positions.push_back(n + c[0] * u + c[1] * v);
        cube.normals.push_back(n);
      }
      for (int k : {0, 1, 2, 0, 2, 3}) cube.indices.push_back(std::uint16_t(base + k));
    }
  return cube;
}

// A UV sphere of radius 1 with smooth vertex normals, triangles wound counter-clockwise from
// outside (the zero-area triangles at the poles are dropped by the importer).
inline CubeData sphereData(int around, int down) {
  CubeData sphere;
  for (int j = 0; j <= down; ++j)
    for (int i = 0; i <= around; ++i) {
      const float theta = 3.14159265f * float(j) / float(down),
                  phi = 6.2831853f * float(i) / float(around);
      const glm::vec3 p(std::sin(theta) * std::cos(phi), std::cos(theta),
                        -std::sin(theta) * std::sin(phi));
      sphere.positions.push_back(p);
      sphere.normals.push_back(p);
    }
  auto at = [around](int i, int j) { return std::uint16_t(j * (around + 1) + i); };
  for (int j = 0; j < down; ++j)
    for (int i = 0; i < around; ++i)
      for (const auto& t : {std::array<std::uint16_t, 3>{at(i, j), at(i, j + 1), at(i + 1, j + 1)},
                            std::array<std::uint16_t, 3>{at(i, j), at(i + 1, j + 1), at(i + 1, j)}})
        sphere.indices.insert(sphere.indices.end(), t.begin(), t.end());
  return sphere;
}

}  // namespace covariant::test
