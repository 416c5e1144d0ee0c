#pragma once

// Typed reads of glTF accessors. Every read checks the accessor against its buffer view and
// the view against its buffer (byteOffset + stride * (count - 1) + elementSize <= byteLength),
// the element type and component type against what the use allows, and float data for
// finiteness. Sparse accessors are applied over their base (a buffer view, or zeros): their
// indices must be strictly increasing and below the accessor's count. Normalized integers
// become floats by the glTF rules (c / 255 unsigned, max(c / 127, -1) signed). Failures are
// InputError "FILE: /accessors/N..." or "FILE: /bufferViews/N".

#include <tiny_gltf.h>
#include <cstdint>
#include <glm/glm.hpp>
#include <initializer_list>
#include <string>
#include <vector>

namespace covariant {

// How integer components may be stored for a use.
enum class IntegerRule {
  kNone,        // FLOAT only
  kNormalized,  // integers must be normalized
  kAny,         // integers, normalized or not (KHR_mesh_quantization's plain integers)
};

class AccessorReader {
 public:
  // `maxBytes` caps what an accessor without a buffer view (all zeros) may allocate.
  AccessorReader(const tinygltf::Model& model, std::string file, std::uint64_t maxBytes);

  // FLOAT VEC3: instancing TRANSLATION and SCALE. `use` names the reader in messages, e.g.
  // "TRANSLATION of EXT_mesh_gpu_instancing of /nodes/3".
  std::vector<glm::vec3> vec3(int accessor, const std::string& use) const;
  // VEC3 in any of `componentTypes`, integers as `rule` allows: POSITION and NORMAL.
  std::vector<glm::vec3> vec3(int accessor, std::initializer_list<int> componentTypes,
                              IntegerRule rule, const std::string& use) const;
  // VEC2 texture coordinates (FLOAT, normalized UNSIGNED_BYTE/SHORT, more with `quantized`).
  std::vector<glm::vec2> texcoords(int accessor, bool quantized, const std::string& use) const;
  // COLOR_n: VEC3 or VEC4 (alpha dropped), FLOAT or normalized UNSIGNED_BYTE/SHORT.
  std::vector<glm::vec3> colors(int accessor, const std::string& use) const;
  // Quaternions and tangents (x, y, z, w) as stored: FLOAT, or normalized BYTE or SHORT.
  std::vector<glm::vec4> quaternions(int accessor, const std::string& use) const;
  // SCALAR UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT.
  std::vector<std::uint32_t> indices(int accessor, const std::string& use) const;

 private:
  struct Layout {
    const unsigned char* data = nullptr;  // nullptr: no buffer view, every element is zero
    std::size_t stride = 0;
    std::size_t count = 0;
    int componentType = 0;
    int components = 0;
    bool normalized = false;
  };

  // The accessor's elements as floats, `layout.components` per element, sparse applied.
  std::vector<float> floats(int accessor, std::initializer_list<int> types,
                            std::initializer_list<int> componentTypes, IntegerRule rule,
                            const std::string& use, int& components) const;
  Layout layout(int accessor, std::initializer_list<int> types,
                std::initializer_list<int> componentTypes, const std::string& use) const;
  // Where the bytes of `count` elements of `elementBytes` start in `view`, checked.
  const unsigned char* viewData(int view, std::size_t byteOffset, std::size_t count,
                                std::size_t elementBytes, std::size_t& stride,
                                const std::string& pointer) const;
  // The sparse indices of `accessor`, checked: strictly increasing, below its count.
  std::vector<std::uint32_t> sparseIndices(int accessor) const;
  [[noreturn]] void fail(const std::string& pointer, const std::string& message) const;

  const tinygltf::Model& model_;
  std::string file_;
  std::uint64_t maxBytes_;
};

}  // namespace covariant
