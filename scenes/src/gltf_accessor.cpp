#include "gltf_accessor.h"

#include <covariant/util/input_error.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

namespace covariant {

namespace {

std::size_t componentBytes(int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

const char* componentName(int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_INT:
      return "INT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return "FLOAT";
    default:
      return "an unknown component type";
  }
}

int componentsOf(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    default:
      return 0;  // matrices: never read here
  }
}

const char* typeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    default:
      return "a matrix type";
  }
}

template <typename T>
T load(const unsigned char* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));  // glTF data is little-endian, like every target here
  return value;
}

// One component by the glTF rules: normalized signed integers are max(c / max, -1), unsigned
// c / max; integers that are not normalized are their value (KHR_mesh_quantization).
float decode(const unsigned char* p, int componentType, bool normalized) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const float c = load<std::int8_t>(p);
      return normalized ? std::max(c / 127.f, -1.f) : c;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      const float c = *p;
      return normalized ? c / 255.f : c;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      const float c = load<std::int16_t>(p);
      return normalized ? std::max(c / 32767.f, -1.f) : c;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      const float c = load<std::uint16_t>(p);
      return normalized ? c / 65535.f : c;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return static_cast<float>(load<std::uint32_t>(p));
    default:
      return load<float>(p);
  }
}

std::uint32_t decodeIndex(const unsigned char* p, int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return load<std::uint16_t>(p);
    default:
      return load<std::uint32_t>(p);
  }
}

bool isInteger(int componentType) {
  return componentType != TINYGLTF_COMPONENT_TYPE_FLOAT;
}

std::string accessorPointer(int accessor) {
  return "/accessors/" + std::to_string(accessor);
}

}  // namespace

AccessorReader::AccessorReader(const tinygltf::Model& model, std::string file,
                               std::uint64_t maxBytes)
    : model_(model), file_(std::move(file)), maxBytes_(maxBytes) {}

void AccessorReader::fail(const std::string& pointer, const std::string& message) const {
  throw InputError(file_ + ": " + pointer, message);
}

const unsigned char* AccessorReader::viewData(int viewIndex, std::size_t byteOffset,
                                              std::size_t count, std::size_t elementBytes,
                                              std::size_t& stride,
                                              const std::string& pointer) const {
  if (viewIndex < 0 || static_cast<std::size_t>(viewIndex) >= model_.bufferViews.size())
    fail(pointer + "/bufferView", "buffer view does not exist");
  const std::string viewPointer = "/bufferViews/" + std::to_string(viewIndex);
  const tinygltf::BufferView& view = model_.bufferViews[static_cast<std::size_t>(viewIndex)];
  if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model_.buffers.size())
    fail(viewPointer + "/buffer", "buffer does not exist");
  const std::vector<unsigned char>& buffer =
      model_.buffers[static_cast<std::size_t>(view.buffer)].data;
  if (view.byteOffset > buffer.size() || view.byteLength > buffer.size() - view.byteOffset)
    fail(viewPointer, "the view runs past the end of buffer " + std::to_string(view.buffer));
  stride = elementBytes;
  if (view.byteStride != 0) {
    if (view.byteStride < elementBytes)
      fail(viewPointer + "/byteStride", "byteStride " + std::to_string(view.byteStride) +
                                            " is smaller than the " + std::to_string(elementBytes) +
                                            "-byte elements of " + pointer);
    stride = view.byteStride;
  }
  // byteOffset + stride * (count - 1) + elementBytes <= byteLength, without overflow.
  const std::size_t available = view.byteLength;
  if (byteOffset > available || available - byteOffset < elementBytes ||
      (count - 1) > (available - byteOffset - elementBytes) / stride)
    fail(pointer, std::to_string(count) + " elements of " + std::to_string(elementBytes) +
                      " bytes (stride " + std::to_string(stride) + ") from byteOffset " +
                      std::to_string(byteOffset) + " do not fit in " + viewPointer + " (" +
                      std::to_string(view.byteLength) + " bytes)");
  return buffer.data() + view.byteOffset + byteOffset;
}

AccessorReader::Layout AccessorReader::layout(int index, std::initializer_list<int> types,
                                              std::initializer_list<int> componentTypes,
                                              const std::string& use) const {
  const std::string pointer = accessorPointer(index);
  if (index < 0 || static_cast<std::size_t>(index) >= model_.accessors.size())
    fail(pointer, "accessor does not exist (the file has " +
                      std::to_string(model_.accessors.size()) + " accessors)");
  const tinygltf::Accessor& accessor = model_.accessors[static_cast<std::size_t>(index)];
  if (std::find(types.begin(), types.end(), accessor.type) == types.end())
    fail(pointer + "/type",
         use + " needs " + typeName(*types.begin()) + ", got " + typeName(accessor.type));
  if (std::find(componentTypes.begin(), componentTypes.end(), accessor.componentType) ==
      componentTypes.end())
    fail(pointer + "/componentType", use + " cannot be " + componentName(accessor.componentType));
  if (accessor.count == 0) fail(pointer + "/count", "an accessor has at least 1 element");
  Layout layout;
  layout.count = accessor.count;
  layout.componentType = accessor.componentType;
  layout.components = componentsOf(accessor.type);
  layout.normalized = accessor.normalized;
  const std::size_t elementBytes =
      componentBytes(accessor.componentType) * static_cast<std::size_t>(layout.components);
  layout.stride = elementBytes;
  // The decoded copy is at least 4 bytes a component, whatever is stored.
  if (accessor.count > maxBytes_ / (4 * static_cast<std::size_t>(layout.components)))
    fail(pointer + "/count",
         "an accessor of " + std::to_string(accessor.count) + " elements exceeds the limit");
  if (accessor.bufferView < 0) return layout;  // all zeros, by the spec (or sparse over zeros)
  layout.data = viewData(accessor.bufferView, accessor.byteOffset, accessor.count, elementBytes,
                         layout.stride, pointer);
  return layout;
}

std::vector<std::uint32_t> AccessorReader::sparseIndices(int index) const {
  const tinygltf::Accessor& accessor = model_.accessors[static_cast<std::size_t>(index)];
  const std::string pointer = accessorPointer(index) + "/sparse";
  const auto count = static_cast<std::size_t>(std::max(accessor.sparse.count, 0));
  if (count < 1) fail(pointer + "/count", "a sparse accessor has at least 1 element");
  if (count > accessor.count)
    fail(pointer + "/count", std::to_string(count) + " sparse elements, more than the " +
                                 std::to_string(accessor.count) + " of the accessor");
  const int type = accessor.sparse.indices.componentType;
  if (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
      type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
    fail(pointer + "/indices/componentType",
         "sparse indices are UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
  std::size_t stride = 0;
  const unsigned char* data =
      viewData(accessor.sparse.indices.bufferView,
               static_cast<std::size_t>(std::max(accessor.sparse.indices.byteOffset, 0)), count,
               componentBytes(type), stride, pointer + "/indices");
  std::vector<std::uint32_t> out(count);
  for (std::size_t k = 0; k < count; ++k) {
    out[k] = decodeIndex(data + k * componentBytes(type), type);
    if (out[k] >= accessor.count)
      fail(pointer + "/indices", "sparse index " + std::to_string(out[k]) + " (element " +
                                     std::to_string(k) + ") is out of range: the accessor has " +
                                     std::to_string(accessor.count) + " elements");
    if (k > 0 && out[k] <= out[k - 1])
      fail(pointer + "/indices", "sparse indices must strictly increase (element " +
                                     std::to_string(k) + " is " + std::to_string(out[k]) +
                                     " after " + std::to_string(out[k - 1]) + ")");
  }
  return out;
}

std::vector<float> AccessorReader::floats(int accessor, std::initializer_list<int> types,
                                          std::initializer_list<int> componentTypes,
                                          IntegerRule rule, const std::string& use,
                                          int& components) const {
  const Layout l = layout(accessor, types, componentTypes, use);
  const std::string pointer = accessorPointer(accessor);
  if (isInteger(l.componentType) && rule == IntegerRule::kNormalized && !l.normalized)
    fail(pointer + "/normalized", use + " stored as integers must be normalized");
  components = l.components;
  const auto c = static_cast<std::size_t>(l.components);
  const std::size_t bytes = componentBytes(l.componentType);
  std::vector<float> out(l.count * c, 0.f);
  if (l.data)
    for (std::size_t i = 0; i < l.count; ++i)
      for (std::size_t k = 0; k < c; ++k)
        out[i * c + k] = decode(l.data + i * l.stride + k * bytes, l.componentType, l.normalized);
  const tinygltf::Accessor& source = model_.accessors[static_cast<std::size_t>(accessor)];
  if (source.sparse.isSparse) {
    const std::vector<std::uint32_t> where = sparseIndices(accessor);
    std::size_t stride = 0;
    const unsigned char* values =
        viewData(source.sparse.values.bufferView,
                 static_cast<std::size_t>(std::max(source.sparse.values.byteOffset, 0)),
                 where.size(), bytes * c, stride, pointer + "/sparse/values");
    for (std::size_t j = 0; j < where.size(); ++j)
      for (std::size_t k = 0; k < c; ++k)
        out[where[j] * c + k] =
            decode(values + j * bytes * c + k * bytes, l.componentType, l.normalized);
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    if (!std::isfinite(out[i]))
      fail(pointer, "element " + std::to_string(i / c) + " is not finite");
  return out;
}

std::vector<glm::vec3> AccessorReader::vec3(int accessor, std::initializer_list<int> componentTypes,
                                            IntegerRule rule, const std::string& use) const {
  int components = 0;
  const std::vector<float> v =
      floats(accessor, {TINYGLTF_TYPE_VEC3}, componentTypes, rule, use, components);
  std::vector<glm::vec3> out(v.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  return out;
}

std::vector<glm::vec3> AccessorReader::vec3(int accessor, const std::string& use) const {
  return vec3(accessor, {TINYGLTF_COMPONENT_TYPE_FLOAT}, IntegerRule::kNone, use);
}

std::vector<glm::vec2> AccessorReader::texcoords(int accessor, bool quantized,
                                                 const std::string& use) const {
  int components = 0;
  const std::vector<float> v =
      quantized ? floats(accessor, {TINYGLTF_TYPE_VEC2},
                         {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                          TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT,
                          TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                         IntegerRule::kAny, use, components)
                : floats(accessor, {TINYGLTF_TYPE_VEC2},
                         {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                          TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                         IntegerRule::kNormalized, use, components);
  std::vector<glm::vec2> out(v.size() / 2);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {v[2 * i], v[2 * i + 1]};
  return out;
}

std::vector<glm::vec3> AccessorReader::colors(int accessor, const std::string& use) const {
  int components = 0;
  const std::vector<float> v =
      floats(accessor, {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4},
             {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
              TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
             IntegerRule::kNormalized, use, components);
  const auto c = static_cast<std::size_t>(components);
  std::vector<glm::vec3> out(v.size() / c);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {v[c * i], v[c * i + 1], v[c * i + 2]};
  return out;
}

std::vector<glm::vec4> AccessorReader::quaternions(int accessor, const std::string& use) const {
  int components = 0;
  const std::vector<float> v = floats(
      accessor, {TINYGLTF_TYPE_VEC4},
      {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT},
      IntegerRule::kNormalized, use, components);
  std::vector<glm::vec4> out(v.size() / 4);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = glm::vec4(v[4 * i], v[4 * i + 1], v[4 * i + 2], v[4 * i + 3]);
  return out;
}

std::vector<std::uint32_t> AccessorReader::indices(int accessor, const std::string& use) const {
  const Layout l =
      layout(accessor, {TINYGLTF_TYPE_SCALAR},
             {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
              TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
             use);
  std::vector<std::uint32_t> out(l.count, 0u);
  if (l.data)
    for (std::size_t i = 0; i < l.count; ++i)
      out[i] = decodeIndex(l.data + i * l.stride, l.componentType);
  const tinygltf::Accessor& source = model_.accessors[static_cast<std::size_t>(accessor)];
  if (source.sparse.isSparse) {
    const std::vector<std::uint32_t> where = sparseIndices(accessor);
    const std::size_t bytes = componentBytes(l.componentType);
    std::size_t stride = 0;
    const unsigned char* values =
        viewData(source.sparse.values.bufferView,
                 static_cast<std::size_t>(std::max(source.sparse.values.byteOffset, 0)),
                 where.size(), bytes, stride, accessorPointer(accessor) + "/sparse/values");
    for (std::size_t j = 0; j < where.size(); ++j)
      out[where[j]] = decodeIndex(values + j * bytes, l.componentType);
  }
  return out;
}

}  // namespace covariant
