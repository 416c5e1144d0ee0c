#pragma once

// Typed reads of glTF accessors. Every read checks the accessor against its buffer view and
// the view against its buffer (byteOffset + stride * (count - 1) + elementSize <= byteLength),
// the element type and component type against what the use allows, and float data for
// finiteness. Failures are InputError "FILE: /accessors/N" or "FILE: /bufferViews/N".

#include <tiny_gltf.h>
#include <cstdint>
#include <glm/glm.hpp>
#include <initializer_list>
#include <string>
#include <vector>

namespace covariant {

class AccessorReader {
 public:
  // `maxBytes` caps what an accessor without a buffer view (all zeros) may allocate.
  AccessorReader(const tinygltf::Model& model, std::string file, std::uint64_t maxBytes);

  // FLOAT VEC3: POSITION, NORMAL, instancing TRANSLATION and SCALE. `use` names the reader in
  // messages, e.g. "POSITION of /meshes/0/primitives/1".
  std::vector<glm::vec3> vec3(int accessor, const std::string& use) const;
  // Quaternions (x, y, z, w) as stored: FLOAT, or normalized BYTE or SHORT.
  std::vector<glm::dvec4> quaternions(int accessor, const std::string& use) const;
  // SCALAR UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT.
  std::vector<std::uint32_t> indices(int accessor, const std::string& use) const;

 private:
  struct Layout {
    const unsigned char* data = nullptr;  // nullptr: no buffer view, every element is zero
    std::size_t stride = 0;
    std::size_t count = 0;
    int componentType = 0;
  };

  Layout layout(int accessor, int type, std::initializer_list<int> componentTypes,
                const std::string& use) const;
  [[noreturn]] void fail(const std::string& pointer, const std::string& message) const;

  const tinygltf::Model& model_;
  std::string file_;
  std::uint64_t maxBytes_;
};

}  // namespace covariant
