#include "gltf_document_check.h"

#include <covariant/scenes/file_source.h>
#include <covariant/scenes/input_error.h>

#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <system_error>
#include <utility>
#include <vector>

#include "gltf_uri.h"

namespace covariant {

namespace {

using Json = nlohmann::json;

// tinygltf's base64 decoder counts in int.
constexpr std::uint64_t kMaxDataUriChars = std::numeric_limits<int>::max() - 1;

const char* const kBufferDataUriPrefixes[] = {"data:application/octet-stream;base64,",
                                              "data:application/gltf-buffer;base64,"};

// Required extensions that either are implemented or only change what this renderer ignores
// anyway (textures, PBR parameters). Anything else, e.g. mesh compression, changes geometry.
bool supportedRequiredExtension(const std::string& name) {
  return name == "EXT_mesh_gpu_instancing" || name == "KHR_lights_punctual" ||
         name == "KHR_mesh_quantization" || name.rfind("KHR_materials_", 0) == 0 ||
         name == "KHR_texture_transform" || name == "KHR_texture_basisu" ||
         name == "EXT_texture_webp";
}

bool isBase64Char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '/';
}

// "meshes" -> "mesh", "bufferViews" -> "bufferView".
std::string singular(const std::string& array) {
  return array == "meshes" ? "mesh" : array.substr(0, array.size() - 1);
}

std::string countOfItems(std::size_t n, const std::string& array) {
  return std::to_string(n) + " " + (n == 1 ? singular(array) : array);
}

class DocumentCheck {
 public:
  DocumentCheck(const Json& document, const GltfDocumentContext& context)
      : doc_(document), context_(context) {}

  void run() {
    checkDepth();
    if (!doc_.is_object()) fail("", "the document is not a JSON object");
    checkAsset();
    checkRequiredExtensions();
    counts();
    checkBuffers();
    checkBufferViews();
    checkAccessors();
    checkMaterials();
    checkMeshes();
    checkCameras();
    checkLights();
    checkNodes();
    checkScenes();
  }

 private:
  [[noreturn]] void fail(const std::string& pointer, const std::string& message) const {
    throw InputError(pointer.empty() ? context_.file : context_.file + ": " + pointer, message);
  }

  // Iterative: a hostile file may nest arrays far deeper than any stack.
  void checkDepth() const {
    std::vector<std::pair<const Json*, std::size_t>> stack{{&doc_, 0}};
    while (!stack.empty()) {
      const auto [value, depth] = stack.back();
      stack.pop_back();
      if (!value->is_structured()) continue;
      if (depth >= context_.limits.maxJsonDepth)
        fail("", "JSON nesting is deeper than " + std::to_string(context_.limits.maxJsonDepth) +
                     " levels");
      for (const Json& child : *value) stack.emplace_back(&child, depth + 1);
    }
  }

  const Json* member(const Json& object, const char* key) const {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }

  // A top-level array (absent: empty), each element an object.
  const Json* array(const char* key) {
    const Json* value = member(doc_, key);
    if (!value) return nullptr;
    const std::string pointer = std::string("/") + key;
    if (!value->is_array()) fail(pointer, "expected an array");
    for (std::size_t i = 0; i < value->size(); ++i)
      if (!(*value)[i].is_object()) fail(pointer + "/" + std::to_string(i), "expected an object");
    return value;
  }

  void counts() {
    for (const char* key : {"buffers", "bufferViews", "accessors", "materials", "meshes", "cameras",
                            "nodes", "scenes"}) {
      const Json* value = array(key);
      count_[key] = value ? value->size() : 0;
    }
  }

  std::size_t countOf(const std::string& key) const { return count_.at(key); }

  const Json& object(const Json& value, const std::string& pointer) const {
    if (!value.is_object()) fail(pointer, "expected an object");
    return value;
  }

  std::uint64_t unsignedInteger(const Json& value, const std::string& pointer) const {
    if (!value.is_number_unsigned())
      fail(pointer,
           std::string("expected a non-negative integer, got ") +
               (value.is_number() ? "a negative or fractional number" : value.type_name()));
    return value.get<std::uint64_t>();
  }

  // An index into the top-level array `target`.
  void index(const Json& value, const std::string& pointer, const std::string& target) const {
    const std::uint64_t i = unsignedInteger(value, pointer);
    const std::size_t n = countOf(target);
    if (i >= n)
      fail(pointer, singular(target) + " " + std::to_string(i) + " does not exist (the file has " +
                        countOfItems(n, target) + ")");
  }

  void optionalIndex(const Json& object, const char* key, const std::string& pointer,
                     const std::string& target) const {
    if (const Json* value = member(object, key)) index(*value, pointer + "/" + key, target);
  }

  double number(const Json& value, const std::string& pointer) const {
    if (!value.is_number())
      fail(pointer, std::string("expected a number, got ") + value.type_name());
    return value.get<double>();
  }

  void numberArray(const Json& object, const char* key, const std::string& pointer,
                   std::size_t size) const {
    const Json* value = member(object, key);
    if (!value) return;
    const std::string here = pointer + "/" + key;
    if (!value->is_array() || value->size() != size)
      fail(here, "expected an array of " + std::to_string(size) + " numbers");
    for (std::size_t i = 0; i < size; ++i) {
      const double x = number((*value)[i], here + "/" + std::to_string(i));
      if (!std::isfinite(x)) fail(here + "/" + std::to_string(i), "number is not finite");
    }
  }

  void checkAsset() const {
    const Json* asset = member(doc_, "asset");
    if (!asset) fail("", "missing required key \"asset\"");
    object(*asset, "/asset");
    const Json* version = member(*asset, "version");
    if (!version || !version->is_string()) fail("/asset", "missing the string \"version\"");
    const std::string& v = version->get_ref<const std::string&>();
    if (v.rfind("2.", 0) != 0)
      fail("/asset/version", "glTF version \"" + v + "\" is not supported (expected 2.x)");
  }

  void checkRequiredExtensions() const {
    const Json* required = member(doc_, "extensionsRequired");
    if (!required) return;
    if (!required->is_array()) fail("/extensionsRequired", "expected an array");
    for (std::size_t i = 0; i < required->size(); ++i) {
      const Json& name = (*required)[i];
      const std::string pointer = "/extensionsRequired/" + std::to_string(i);
      if (!name.is_string()) fail(pointer, "expected a string");
      if (!supportedRequiredExtension(name.get<std::string>()))
        fail(pointer, "required extension " + name.get<std::string>() + " is not supported");
    }
  }

  void checkBuffers() {
    requireMemory(0);
    const Json* buffers = member(doc_, "buffers");
    if (!buffers) return;
    std::uint64_t total = 0;
    for (std::size_t i = 0; i < buffers->size(); ++i) {
      const Json& buffer = (*buffers)[i];
      const std::string pointer = "/buffers/" + std::to_string(i);
      const Json* lengthValue = member(buffer, "byteLength");
      if (!lengthValue) fail(pointer, "missing required key \"byteLength\"");
      const std::uint64_t length = unsignedInteger(*lengthValue, pointer + "/byteLength");
      if (length == 0) fail(pointer + "/byteLength", "a buffer has at least 1 byte");
      // Before anything is read or decoded.
      if (length > context_.limits.maxBufferBytes)
        fail(pointer + "/byteLength", "buffer of " + std::to_string(length) +
                                          " bytes exceeds the limit of " +
                                          std::to_string(context_.limits.maxBufferBytes));
      total += length;
      if (total > context_.limits.maxTotalBufferBytes)
        fail(pointer + "/byteLength", "the buffers exceed the total limit of " +
                                          std::to_string(context_.limits.maxTotalBufferBytes) +
                                          " bytes");
      byteLength_.push_back(length);
      requireMemory(total);
      const Json* uri = member(buffer, "uri");
      if (!uri) {
        checkBinChunkBuffer(i, length, pointer);
        continue;
      }
      if (!uri->is_string()) fail(pointer + "/uri", "expected a string");
      const std::string& text = uri->get_ref<const std::string&>();
      if (text.rfind("data:", 0) == 0)
        checkDataUri(text, length, pointer + "/uri");
      else
        checkFileUri(text, length, pointer + "/uri");
    }
  }

  // The file, nlohmann's document of it and the text given to tinygltf, tinygltf's document; each
  // buffer decoded by tinygltf, and copied into meshes at most once more.
  void requireMemory(std::uint64_t bufferBytes) const {
    const double estimate = 4.0 * double(context_.fileBytes) + 3.0 * double(bufferBytes);
    if (estimate > double(context_.memoryBudget))
      throw ResourceError(context_.file + ": loading the model needs about " +
                          std::to_string(std::uint64_t(estimate) >> 20) + " MiB, more than the " +
                          std::to_string(context_.memoryBudget >> 20) + " MiB available");
  }

  void checkBinChunkBuffer(std::size_t i, std::uint64_t length, const std::string& pointer) const {
    if (!context_.binary)
      fail(pointer, "missing \"uri\" (only a .glb file has an embedded buffer)");
    if (i != 0) fail(pointer, "missing \"uri\": only buffer 0 can be the GLB's BIN chunk");
    if (context_.binChunkBytes == 0) fail(pointer, "the GLB file has no BIN chunk for this buffer");
    if (length > context_.binChunkBytes)
      fail(pointer + "/byteLength", "byteLength " + std::to_string(length) +
                                        " is larger than the BIN chunk (" +
                                        std::to_string(context_.binChunkBytes) + " bytes)");
  }

  void checkDataUri(const std::string& uri, std::uint64_t length,
                    const std::string& pointer) const {
    std::size_t start = std::string::npos;
    for (const char* prefix : kBufferDataUriPrefixes)
      if (uri.rfind(prefix, 0) == 0) start = std::char_traits<char>::length(prefix);
    if (start == std::string::npos)
      fail(pointer,
           "unsupported data URI (expected data:application/octet-stream;base64, or "
           "data:application/gltf-buffer;base64,)");
    if (uri.size() - start > kMaxDataUriChars) fail(pointer, "data URI is too long");
    std::size_t end = uri.size();
    for (int pad = 0; pad < 2 && end > start && uri[end - 1] == '='; ++pad) --end;
    for (std::size_t k = start; k < end; ++k)
      if (!isBase64Char(uri[k]))
        fail(pointer, "data URI is not valid base64 (character " + std::to_string(k - start) +
                          " of the payload)");
    const std::size_t chars = end - start;
    if (chars % 4 == 1) fail(pointer, "data URI is not valid base64 (truncated)");
    const std::uint64_t decoded = chars / 4 * 3 + (chars % 4 ? chars % 4 - 1 : 0);
    if (decoded != length)
      fail(pointer, "data URI decodes to " + std::to_string(decoded) + " bytes but byteLength is " +
                        std::to_string(length));
  }

  void checkFileUri(const std::string& uri, std::uint64_t length,
                    const std::string& pointer) const {
    const std::optional<std::string> decoded = decodeUriPath(uri);
    if (!decoded) fail(pointer, "malformed percent escape in the URI");
    if (std::string problem = relativeUriProblem(*decoded); !problem.empty())
      fail(pointer, problem);
    const std::filesystem::path path = context_.folder / *decoded;
    FileSource& files = fileSource();
    if (!files.status(path.string()).exists)
      fail(pointer, "buffer file \"" + *decoded + "\" not found next to the model");
    const std::optional<std::filesystem::path> inside = resolveInside(context_.folder, path);
    if (!inside)
      fail(pointer, "buffer file \"" + *decoded + "\" resolves outside the model's folder");
    const FileStatus status = files.status(inside->string());
    if (!status.regular) fail(pointer, "buffer file \"" + *decoded + "\" is not a regular file");
    if (!status.size) fail(pointer, "cannot read the size of buffer file \"" + *decoded + "\"");
    const std::uint64_t size = *status.size;
    if (size > context_.limits.maxFileBytes)
      fail(pointer, "buffer file \"" + *decoded + "\" exceeds the limit of " +
                        std::to_string(context_.limits.maxFileBytes) + " bytes");
    if (size != length)
      fail(pointer, "buffer file \"" + *decoded + "\" has " + std::to_string(size) +
                        " bytes but byteLength is " + std::to_string(length));
  }

  void checkBufferViews() const {
    const Json* views = member(doc_, "bufferViews");
    if (!views) return;
    for (std::size_t i = 0; i < views->size(); ++i) {
      const Json& view = (*views)[i];
      const std::string pointer = "/bufferViews/" + std::to_string(i);
      const Json* buffer = member(view, "buffer");
      if (!buffer) fail(pointer, "missing required key \"buffer\"");
      index(*buffer, pointer + "/buffer", "buffers");
      const std::uint64_t b = buffer->get<std::uint64_t>();
      std::uint64_t offset = 0;
      if (const Json* value = member(view, "byteOffset"))
        offset = unsignedInteger(*value, pointer + "/byteOffset");
      const Json* lengthValue = member(view, "byteLength");
      if (!lengthValue) fail(pointer, "missing required key \"byteLength\"");
      const std::uint64_t length = unsignedInteger(*lengthValue, pointer + "/byteLength");
      if (length == 0) fail(pointer + "/byteLength", "a buffer view has at least 1 byte");
      if (const Json* value = member(view, "byteStride")) {
        const std::uint64_t stride = unsignedInteger(*value, pointer + "/byteStride");
        if (stride < 4 || stride > 252 || stride % 4 != 0)
          fail(pointer + "/byteStride",
               "byteStride must be a multiple of 4 from 4 to 252, got " + std::to_string(stride));
      }
      if (offset > byteLength_[b] || length > byteLength_[b] - offset)
        fail(pointer, "bytes " + std::to_string(offset) + " + " + std::to_string(length) +
                          " run past the end of buffer " + std::to_string(b) + " (" +
                          std::to_string(byteLength_[b]) + " bytes)");
    }
  }

  void checkAccessors() const {
    const Json* accessors = member(doc_, "accessors");
    if (!accessors) return;
    for (std::size_t i = 0; i < accessors->size(); ++i) {
      const Json& accessor = (*accessors)[i];
      const std::string pointer = "/accessors/" + std::to_string(i);
      optionalIndex(accessor, "bufferView", pointer, "bufferViews");
      if (const Json* value = member(accessor, "byteOffset"))
        unsignedInteger(*value, pointer + "/byteOffset");
      if (const Json* value = member(accessor, "count"))
        unsignedInteger(*value, pointer + "/count");
      if (const Json* value = member(accessor, "componentType"))
        unsignedInteger(*value, pointer + "/componentType");
    }
  }

  void checkMaterials() const {
    const Json* materials = member(doc_, "materials");
    if (!materials) return;
    for (std::size_t i = 0; i < materials->size(); ++i) {
      const std::string pointer = "/materials/" + std::to_string(i);
      const Json* pbr = member((*materials)[i], "pbrMetallicRoughness");
      if (!pbr) continue;
      object(*pbr, pointer + "/pbrMetallicRoughness");
      numberArray(*pbr, "baseColorFactor", pointer + "/pbrMetallicRoughness", 4);
      if (const Json* factor = member(*pbr, "baseColorFactor"))
        for (std::size_t k = 0; k < 4; ++k) {
          const double x = (*factor)[k].get<double>();
          if (!(x >= 0.0 && x <= 1.0))
            fail(pointer + "/pbrMetallicRoughness/baseColorFactor/" + std::to_string(k),
                 "expected a number from 0 to 1");
        }
    }
  }

  void checkMeshes() const {
    const Json* meshes = member(doc_, "meshes");
    if (!meshes) return;
    for (std::size_t m = 0; m < meshes->size(); ++m) {
      const std::string pointer = "/meshes/" + std::to_string(m);
      const Json* primitives = member((*meshes)[m], "primitives");
      // tinygltf drops primitives it cannot parse, which would shift the indices of the rest.
      if (!primitives || !primitives->is_array() || primitives->empty())
        fail(pointer + (primitives ? "/primitives" : ""),
             "expected a non-empty array \"primitives\"");
      for (std::size_t p = 0; p < primitives->size(); ++p) {
        const std::string here = pointer + "/primitives/" + std::to_string(p);
        const Json& primitive = object((*primitives)[p], here);
        const Json* attributes = member(primitive, "attributes");
        if (!attributes) fail(here, "missing required key \"attributes\"");
        object(*attributes, here + "/attributes");
        for (const auto& item : attributes->items())
          index(item.value(), here + "/attributes/" + item.key(), "accessors");
        optionalIndex(primitive, "indices", here, "accessors");
        optionalIndex(primitive, "material", here, "materials");
        if (const Json* mode = member(primitive, "mode"))
          if (unsignedInteger(*mode, here + "/mode") > 6)
            fail(here + "/mode", "mode " + mode->dump() + " is not one of 0-6");
      }
    }
  }

  void checkCameras() const {
    const Json* cameras = member(doc_, "cameras");
    if (!cameras) return;
    for (std::size_t i = 0; i < cameras->size(); ++i) {
      const std::string pointer = "/cameras/" + std::to_string(i);
      const Json& camera = (*cameras)[i];
      const Json* type = member(camera, "type");
      if (!type || !type->is_string()) fail(pointer, "missing the string \"type\"");
      if (*type != "perspective") continue;  // orthographic cameras are ignored
      const Json* perspective = member(camera, "perspective");
      if (!perspective) fail(pointer, "missing required key \"perspective\"");
      object(*perspective, pointer + "/perspective");
      const std::string here = pointer + "/perspective";
      const Json* yfov = member(*perspective, "yfov");
      if (!yfov) fail(here, "missing required key \"yfov\"");
      const double fov = number(*yfov, here + "/yfov");
      if (!(fov > 0.0 && fov < 3.14159))
        fail(here + "/yfov", "yfov must be between 0 and pi radians (exclusive)");
      const Json* znear = member(*perspective, "znear");
      if (!znear) fail(here, "missing required key \"znear\"");
      if (!(number(*znear, here + "/znear") > 0.0)) fail(here + "/znear", "znear must be positive");
      if (const Json* aspect = member(*perspective, "aspectRatio")) {
        const double a = number(*aspect, here + "/aspectRatio");
        if (!(a > 0.0 && a < 1e4)) fail(here + "/aspectRatio", "aspectRatio must be positive");
      }
    }
  }

  void checkLights() {
    count_["lights"] = 0;
    const Json* extensions = member(doc_, "extensions");
    if (!extensions || !extensions->is_object()) return;
    const Json* punctual = member(*extensions, "KHR_lights_punctual");
    if (!punctual) return;
    const std::string pointer = "/extensions/KHR_lights_punctual";
    object(*punctual, pointer);
    const Json* lights = member(*punctual, "lights");
    if (!lights) return;
    if (!lights->is_array()) fail(pointer + "/lights", "expected an array");
    count_["lights"] = lights->size();
    for (std::size_t i = 0; i < lights->size(); ++i) {
      const std::string here = pointer + "/lights/" + std::to_string(i);
      const Json& light = object((*lights)[i], here);
      const Json* type = member(light, "type");
      if (!type || !type->is_string()) fail(here, "missing the string \"type\"");
      if (*type != "directional" && *type != "point" && *type != "spot")
        fail(here + "/type", "unknown light type (expected directional, point or spot)");
      if (*type == "spot" && !member(light, "spot")) fail(here, "missing required key \"spot\"");
      numberArray(light, "color", here, 3);
      if (const Json* color = member(light, "color"))
        for (std::size_t k = 0; k < 3; ++k)
          if (!((*color)[k].get<double>() >= 0.0))
            fail(here + "/color/" + std::to_string(k), "expected a number >= 0");
      if (const Json* intensity = member(light, "intensity")) {
        const double x = number(*intensity, here + "/intensity");
        if (!(x >= 0.0 && std::isfinite(x))) fail(here + "/intensity", "expected a number >= 0");
      }
    }
  }

  void checkNodes() const {
    const Json* nodes = member(doc_, "nodes");
    if (!nodes) return;
    for (std::size_t i = 0; i < nodes->size(); ++i) {
      const Json& node = (*nodes)[i];
      const std::string pointer = "/nodes/" + std::to_string(i);
      optionalIndex(node, "mesh", pointer, "meshes");
      optionalIndex(node, "camera", pointer, "cameras");
      if (const Json* children = member(node, "children")) {
        if (!children->is_array()) fail(pointer + "/children", "expected an array");
        for (std::size_t k = 0; k < children->size(); ++k)
          index((*children)[k], pointer + "/children/" + std::to_string(k), "nodes");
      }
      numberArray(node, "matrix", pointer, 16);
      numberArray(node, "translation", pointer, 3);
      numberArray(node, "rotation", pointer, 4);
      numberArray(node, "scale", pointer, 3);
      // tinygltf would silently keep the matrix and drop the rest.
      if (member(node, "matrix") &&
          (member(node, "translation") || member(node, "rotation") || member(node, "scale")))
        fail(pointer, "a node has either \"matrix\" or translation/rotation/scale, not both");
      const Json* extensions = member(node, "extensions");
      if (!extensions) continue;
      object(*extensions, pointer + "/extensions");
      if (const Json* instancing = member(*extensions, "EXT_mesh_gpu_instancing")) {
        const std::string here = pointer + "/extensions/EXT_mesh_gpu_instancing";
        object(*instancing, here);
        const Json* attributes = member(*instancing, "attributes");
        if (!attributes) fail(here, "missing required key \"attributes\"");
        object(*attributes, here + "/attributes");
        for (const auto& item : attributes->items())
          index(item.value(), here + "/attributes/" + item.key(), "accessors");
      }
      if (const Json* light = member(*extensions, "KHR_lights_punctual")) {
        const std::string here = pointer + "/extensions/KHR_lights_punctual";
        object(*light, here);
        const Json* value = member(*light, "light");
        if (!value) fail(here, "missing required key \"light\"");
        index(*value, here + "/light", "lights");
      }
    }
  }

  void checkScenes() const {
    if (const Json* scene = member(doc_, "scene")) index(*scene, "/scene", "scenes");
    const Json* scenes = member(doc_, "scenes");
    if (!scenes) return;
    for (std::size_t s = 0; s < scenes->size(); ++s) {
      const std::string pointer = "/scenes/" + std::to_string(s);
      const Json* nodes = member((*scenes)[s], "nodes");
      if (!nodes) continue;
      if (!nodes->is_array()) fail(pointer + "/nodes", "expected an array");
      for (std::size_t k = 0; k < nodes->size(); ++k)
        index((*nodes)[k], pointer + "/nodes/" + std::to_string(k), "nodes");
    }
  }

  const Json& doc_;
  const GltfDocumentContext& context_;
  std::map<std::string, std::size_t> count_;
  std::vector<std::uint64_t> byteLength_;
};

}  // namespace

void checkGltfDocument(const nlohmann::json& document, const GltfDocumentContext& context) {
  DocumentCheck(document, context).run();
}

}  // namespace covariant
