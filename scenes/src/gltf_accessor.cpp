#include "gltf_accessor.h"

#include <covariant/geometry/input_error.h>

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

}  // namespace

AccessorReader::AccessorReader(const tinygltf::Model& model, std::string file,
                               std::uint64_t maxBytes)
    : model_(model), file_(std::move(file)), maxBytes_(maxBytes) {}

void AccessorReader::fail(const std::string& pointer, const std::string& message) const {
  throw InputError(file_ + ": " + pointer, message);
}

AccessorReader::Layout AccessorReader::layout(int index, int type,
                                              std::initializer_list<int> componentTypes,
                                              const std::string& use) const {
  const std::string pointer = "/accessors/" + std::to_string(index);
  if (index < 0 || static_cast<std::size_t>(index) >= model_.accessors.size())
    fail(pointer, "accessor does not exist (the file has " +
                      std::to_string(model_.accessors.size()) + " accessors)");
  const tinygltf::Accessor& accessor = model_.accessors[static_cast<std::size_t>(index)];
  if (accessor.type != type)
    fail(pointer + "/type",
         std::string(use) + " needs " + typeName(type) + ", got " + typeName(accessor.type));
  if (std::find(componentTypes.begin(), componentTypes.end(), accessor.componentType) ==
      componentTypes.end())
    fail(pointer + "/componentType", use + " cannot be " + componentName(accessor.componentType));
  if (accessor.sparse.isSparse) fail(pointer + "/sparse", "sparse accessors are not supported");
  if (accessor.count == 0) fail(pointer + "/count", "an accessor has at least 1 element");
  const std::size_t elementBytes =
      componentBytes(accessor.componentType) * static_cast<std::size_t>(componentsOf(type));

  Layout layout;
  layout.count = accessor.count;
  layout.componentType = accessor.componentType;
  layout.stride = elementBytes;
  if (accessor.bufferView < 0) {
    // All zeros, by the spec; the count alone decides the allocation, so it is capped.
    if (accessor.count > maxBytes_ / elementBytes)
      fail(pointer + "/count", "an accessor without a bufferView of " +
                                   std::to_string(accessor.count) + " elements exceeds the limit");
    return layout;
  }
  const std::string viewPointer = "/bufferViews/" + std::to_string(accessor.bufferView);
  if (static_cast<std::size_t>(accessor.bufferView) >= model_.bufferViews.size())
    fail(pointer + "/bufferView", "buffer view does not exist");
  const tinygltf::BufferView& view =
      model_.bufferViews[static_cast<std::size_t>(accessor.bufferView)];
  if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model_.buffers.size())
    fail(viewPointer + "/buffer", "buffer does not exist");
  const std::vector<unsigned char>& buffer =
      model_.buffers[static_cast<std::size_t>(view.buffer)].data;
  if (view.byteOffset > buffer.size() || view.byteLength > buffer.size() - view.byteOffset)
    fail(viewPointer, "the view runs past the end of buffer " + std::to_string(view.buffer));
  if (view.byteStride != 0) {
    if (view.byteStride < elementBytes)
      fail(viewPointer + "/byteStride", "byteStride " + std::to_string(view.byteStride) +
                                            " is smaller than the " + std::to_string(elementBytes) +
                                            "-byte elements of " + pointer);
    layout.stride = view.byteStride;
  }
  // byteOffset + stride * (count - 1) + elementBytes <= byteLength, without overflow.
  const std::size_t available = view.byteLength;
  if (accessor.byteOffset > available || available - accessor.byteOffset < elementBytes ||
      (accessor.count - 1) > (available - accessor.byteOffset - elementBytes) / layout.stride)
    fail(pointer, std::to_string(accessor.count) + " elements of " + std::to_string(elementBytes) +
                      " bytes (stride " + std::to_string(layout.stride) + ") from byteOffset " +
                      std::to_string(accessor.byteOffset) + " do not fit in " + viewPointer + " (" +
                      std::to_string(view.byteLength) + " bytes)");
  layout.data = buffer.data() + view.byteOffset + accessor.byteOffset;
  return layout;
}

std::vector<glm::vec3> AccessorReader::vec3(int accessor, const std::string& use) const {
  const Layout l = layout(accessor, TINYGLTF_TYPE_VEC3, {TINYGLTF_COMPONENT_TYPE_FLOAT}, use);
  std::vector<glm::vec3> out(l.count, glm::vec3(0.f));
  if (!l.data) return out;
  for (std::size_t i = 0; i < l.count; ++i) {
    const unsigned char* p = l.data + i * l.stride;
    const glm::vec3 v(load<float>(p), load<float>(p + 4), load<float>(p + 8));
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      fail("/accessors/" + std::to_string(accessor),
           "element " + std::to_string(i) + " is not finite");
    out[i] = v;
  }
  return out;
}

std::vector<glm::dvec4> AccessorReader::quaternions(int accessor, const std::string& use) const {
  const Layout l = layout(
      accessor, TINYGLTF_TYPE_VEC4,
      {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT},
      use);
  const std::string pointer = "/accessors/" + std::to_string(accessor);
  if (l.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT &&
      !model_.accessors[static_cast<std::size_t>(accessor)].normalized)
    fail(pointer + "/normalized", use + " stored as integers must be normalized");
  std::vector<glm::dvec4> out(l.count, glm::dvec4(0.0));
  if (!l.data) return out;
  for (std::size_t i = 0; i < l.count; ++i) {
    const unsigned char* p = l.data + i * l.stride;
    glm::dvec4 q;
    for (int c = 0; c < 4; ++c) {
      const std::size_t k = static_cast<std::size_t>(c);
      switch (l.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
          q[c] = static_cast<double>(load<float>(p + 4 * k));
          break;
        case TINYGLTF_COMPONENT_TYPE_BYTE:  // the glTF rule: max(c / 127, -1)
          q[c] = std::max(load<std::int8_t>(p + k) / 127.0, -1.0);
          break;
        default:
          q[c] = std::max(load<std::int16_t>(p + 2 * k) / 32767.0, -1.0);
          break;
      }
    }
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) || !std::isfinite(q.w))
      fail(pointer, "element " + std::to_string(i) + " is not finite");
    out[i] = q;
  }
  return out;
}

std::vector<std::uint32_t> AccessorReader::indices(int accessor, const std::string& use) const {
  const Layout l =
      layout(accessor, TINYGLTF_TYPE_SCALAR,
             {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
              TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
             use);
  std::vector<std::uint32_t> out(l.count, 0u);
  if (!l.data) return out;
  for (std::size_t i = 0; i < l.count; ++i) {
    const unsigned char* p = l.data + i * l.stride;
    switch (l.componentType) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        out[i] = *p;
        break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        out[i] = load<std::uint16_t>(p);
        break;
      default:
        out[i] = load<std::uint32_t>(p);
        break;
    }
  }
  return out;
}

}  // namespace covariant
