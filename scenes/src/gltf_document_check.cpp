#include "gltf_document_check.h"

#include <covariant/util/file_source.h>
#include <covariant/util/input_error.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <system_error>
#include <utility>
#include <vector>

#include "gltf_schema.h"
#include "gltf_uri.h"

namespace covariant {

namespace {

using Json = nlohmann::json;

// tinygltf's base64 decoder counts in int.
constexpr std::uint64_t kMaxDataUriChars = std::numeric_limits<int>::max() - 1;

const char* const kBufferDataUriPrefixes[] = {"data:application/octet-stream;base64,",
                                              "data:application/gltf-buffer;base64,"};
const char* const kImageDataUriPrefixes[] = {"data:image/png;base64,", "data:image/jpeg;base64,",
                                             "data:image/ktx2;base64,"};

// Required extensions that either are implemented or only change what this renderer ignores
// anyway (textures, PBR parameters). Anything else, e.g. mesh compression, changes geometry.
bool supportedRequiredExtension(const std::string& name) {
  return name == "EXT_mesh_gpu_instancing" || name == "KHR_lights_punctual" ||
         name == "KHR_mesh_quantization" || name.rfind("KHR_materials_", 0) == 0 ||
         name == "KHR_texture_transform" || name == "KHR_texture_basisu" ||
         name == "EXT_texture_webp";
}

// Extensions the importer reads; any other extension a file uses changes nothing it renders.
bool implementedExtension(const std::string& name) {
  return name == "EXT_mesh_gpu_instancing" || name == "KHR_lights_punctual" ||
         name == "KHR_mesh_quantization" || name == "KHR_materials_emissive_strength" ||
         name == "KHR_materials_unlit" || name == "KHR_texture_transform";
}

std::vector<std::string> ignoredExtensionNotes(const Json& document, const std::string& file) {
  std::vector<std::string> notes;
  const auto used = document.find("extensionsUsed");
  if (used == document.end()) return notes;
  for (std::size_t i = 0; i < used->size(); ++i) {
    const std::string& name = (*used)[i].get_ref<const std::string&>();
    if (!implementedExtension(name))
      notes.push_back(file + ": /extensionsUsed/" + std::to_string(i) + ": extension " + name +
                      " is not supported; what it adds is ignored");
  }
  return notes;
}

bool isBase64Char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '/';
}

class DocumentCheck {
 public:
  DocumentCheck(const Json& document, const GltfDocumentContext& context)
      : doc_(document), context_(context) {}

  void run() {
    checkDepth();
    if (!doc_.is_object()) fail("", "the document is not a JSON object");
    checkGltfSchema(doc_, context_.file);
    checkAsset();
    checkRequiredExtensions();
    checkBuffers();
    checkBufferViews();
    checkAccessors();
    checkImages();
    checkCameras();
    checkLights();
    checkNodes();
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

  // The schema has checked the types: what is present is an integer >= 0 (JavaScript's 2.0 too).
  static std::uint64_t integer(const Json& object, const char* key, std::uint64_t fallback = 0) {
    const auto it = object.find(key);
    return it == object.end() ? fallback : it->get<std::uint64_t>();
  }

  void checkAsset() const {
    const std::string& v = doc_.at("asset").at("version").get_ref<const std::string&>();
    if (v.rfind("2.", 0) != 0)
      fail("/asset/version", "glTF version \"" + v + "\" is not supported (expected 2.x)");
  }

  void checkRequiredExtensions() const {
    const Json* required = member(doc_, "extensionsRequired");
    if (!required) return;
    for (std::size_t i = 0; i < required->size(); ++i) {
      const std::string& name = (*required)[i].get_ref<const std::string&>();
      if (!supportedRequiredExtension(name))
        fail("/extensionsRequired/" + std::to_string(i),
             "required extension " + name + " is not supported");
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
      const std::uint64_t length = integer(buffer, "byteLength");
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
    const std::uint64_t decoded = base64Length(uri, start, pointer);
    if (decoded != length)
      fail(pointer, "data URI decodes to " + std::to_string(decoded) + " bytes but byteLength is " +
                        std::to_string(length));
  }

  // The decoded size of the base64 payload from `start`, which must be valid.
  std::uint64_t base64Length(const std::string& uri, std::size_t start,
                             const std::string& pointer) const {
    if (uri.size() - start > kMaxDataUriChars) fail(pointer, "data URI is too long");
    std::size_t end = uri.size();
    for (int pad = 0; pad < 2 && end > start && uri[end - 1] == '='; ++pad) --end;
    for (std::size_t k = start; k < end; ++k)
      if (!isBase64Char(uri[k]))
        fail(pointer, "data URI is not valid base64 (character " + std::to_string(k - start) +
                          " of the payload)");
    const std::size_t chars = end - start;
    if (chars % 4 == 1) fail(pointer, "data URI is not valid base64 (truncated)");
    return chars / 4 * 3 + (chars % 4 ? chars % 4 - 1 : 0);
  }

  void checkFileUri(const std::string& uri, std::uint64_t length,
                    const std::string& pointer) const {
    const std::uint64_t size = checkReferencedFile(uri, "buffer file", pointer);
    if (size != length)
      fail(pointer, "buffer file \"" + *decodeUriPath(uri) + "\" has " + std::to_string(size) +
                        " bytes but byteLength is " + std::to_string(length));
  }

  // The size of the file a relative URI names (`what`: "buffer file", "image file"): inside the
  // model's folder, a regular file, within the file size limit.
  std::uint64_t checkReferencedFile(const std::string& uri, const std::string& what,
                                    const std::string& pointer) const {
    const std::optional<std::string> decoded = decodeUriPath(uri);
    if (!decoded) fail(pointer, "malformed percent escape in the URI");
    if (std::string problem = relativeUriProblem(*decoded); !problem.empty())
      fail(pointer, problem);
    const std::filesystem::path path = context_.folder / *decoded;
    FileSource& files = fileSource();
    const std::string named = what + " \"" + *decoded + "\"";
    if (!files.status(path.string()).exists) fail(pointer, named + " not found next to the model");
    const std::optional<std::filesystem::path> inside = resolveInside(context_.folder, path);
    if (!inside) fail(pointer, named + " resolves outside the model's folder");
    const FileStatus status = files.status(inside->string());
    if (!status.regular) fail(pointer, named + " is not a regular file");
    if (!status.size) fail(pointer, "cannot read the size of " + named);
    if (*status.size > context_.limits.maxFileBytes)
      fail(pointer, named + " exceeds the limit of " +
                        std::to_string(context_.limits.maxFileBytes) + " bytes");
    return *status.size;
  }

  // An image is a data URI, a file inside the model's folder, or a buffer view (then with a
  // mimeType, as the spec requires); its bytes are decoded only if a material uses it.
  void checkImages() const {
    const Json* images = member(doc_, "images");
    if (!images) return;
    for (std::size_t i = 0; i < images->size(); ++i) {
      const Json& image = (*images)[i];
      const std::string pointer = "/images/" + std::to_string(i);
      const Json* uri = member(image, "uri");
      const bool view = member(image, "bufferView") != nullptr;
      if (!uri == !view) fail(pointer, "an image has either \"uri\" or \"bufferView\", not both");
      if (view && !member(image, "mimeType"))
        fail(pointer, "missing \"mimeType\" (required with \"bufferView\")");
      if (const Json* mime = member(image, "mimeType"); mime && *mime == "image/ktx2")
        checkKtx2Allowed(pointer + "/mimeType");
      if (uri) checkImageUri(uri->get_ref<const std::string&>(), pointer + "/uri");
    }
  }

  // KTX2 images belong to KHR_texture_basisu (never decoded: its textures are rendered
  // without them); without the extension, image/ktx2 is not a glTF 2.0 mimeType.
  void checkKtx2Allowed(const std::string& pointer) const {
    const Json* used = member(doc_, "extensionsUsed");
    if (!used || std::find(used->begin(), used->end(), "KHR_texture_basisu") == used->end())
      fail(pointer,
           "value \"image/ktx2\" is not one of \"image/jpeg\", \"image/png\" (image/ktx2 "
           "comes with KHR_texture_basisu, which extensionsUsed does not list)");
  }

  void checkImageUri(const std::string& uri, const std::string& pointer) const {
    if (uri.rfind("data:", 0) != 0) {
      checkReferencedFile(uri, "image file", pointer);
      return;
    }
    for (const char* prefix : kImageDataUriPrefixes)
      if (uri.rfind(prefix, 0) == 0) {
        if (base64Length(uri, std::char_traits<char>::length(prefix), pointer) >
            context_.limits.maxFileBytes)
          fail(pointer, "the image exceeds the limit of " +
                            std::to_string(context_.limits.maxFileBytes) + " bytes");
        return;
      }
    fail(pointer,
         "unsupported data URI (expected data:image/png;base64, or data:image/jpeg;base64,, or "
         "data:image/ktx2;base64, with KHR_texture_basisu)");
  }

  void checkBufferViews() const {
    const Json* views = member(doc_, "bufferViews");
    if (!views) return;
    for (std::size_t i = 0; i < views->size(); ++i) {
      const Json& view = (*views)[i];
      const std::uint64_t b = integer(view, "buffer"), offset = integer(view, "byteOffset"),
                          length = integer(view, "byteLength");
      if (offset > byteLength_[b] || length > byteLength_[b] - offset)
        fail("/bufferViews/" + std::to_string(i),
             "bytes " + std::to_string(offset) + " + " + std::to_string(length) +
                 " run past the end of buffer " + std::to_string(b) + " (" +
                 std::to_string(byteLength_[b]) + " bytes)");
    }
  }

  // What the specification asks of a projection beyond the schema, as the glTF-Validator checks
  // it (CAMERA_XMAG_YMAG_ZERO, CAMERA_ZFAR_LEQUAL_ZNEAR), on orthographic cameras too although
  // they are ignored: a file the validator calls broken is refused.
  void checkProjection(const Json& projection, const std::string& here, bool orthographic) const {
    if (orthographic)
      for (const char* key : {"xmag", "ymag"})
        if (projection.at(key).get<double>() == 0.0)
          fail(here + "/" + key, std::string(key) + " must not be 0 (a zero-sized view)");
    const Json* zfar = member(projection, "zfar");
    if (zfar && !(zfar->get<double>() > projection.at("znear").get<double>()))
      fail(here, "zfar must be greater than znear");
  }

  // Beyond the schema: the field of view a pinhole camera can have.
  void checkCameras() const {
    const Json* cameras = member(doc_, "cameras");
    if (!cameras) return;
    for (std::size_t i = 0; i < cameras->size(); ++i) {
      const bool orthographic = (*cameras)[i].at("type") == "orthographic";
      const std::string camera = "/cameras/" + std::to_string(i);
      const char* type = orthographic ? "orthographic" : "perspective";
      if (const Json* projection = member((*cameras)[i], type))
        checkProjection(*projection, camera + "/" + type, orthographic);
      if (orthographic) continue;  // otherwise ignored
      const std::string here = "/cameras/" + std::to_string(i) + "/perspective";
      const Json* perspective = member((*cameras)[i], "perspective");
      if (!perspective)
        fail("/cameras/" + std::to_string(i), "missing required key \"perspective\"");
      if (!(perspective->at("yfov").get<double>() < 3.14159))
        fail(here + "/yfov", "yfov must be between 0 and pi radians (exclusive)");
      if (const Json* aspect = member(*perspective, "aspectRatio"))
        if (!(aspect->get<double>() < 1e4))
          fail(here + "/aspectRatio", "aspectRatio must be less than 10000");
    }
  }

  // Only byte and short integers map to [0, 1] or [-1, 1]; the validator's
  // ACCESSOR_NORMALIZED_INVALID, which tinygltf would pass on and the reader ignore.
  void checkAccessors() const {
    const Json* accessors = member(doc_, "accessors");
    if (!accessors) return;
    for (std::size_t i = 0; i < accessors->size(); ++i) {
      const Json& accessor = (*accessors)[i];
      const Json* normalized = member(accessor, "normalized");
      const std::uint64_t type = integer(accessor, "componentType");
      if (normalized && normalized->get<bool>() && (type == 5125 || type == 5126))
        fail("/accessors/" + std::to_string(i) + "/normalized",
             std::string("a ") + (type == 5126 ? "FLOAT" : "UNSIGNED_INT") +
                 " accessor cannot be normalized (only bytes and shorts can)");
    }
  }

  void checkLights() const {
    const Json* extensions = member(doc_, "extensions");
    const Json* punctual = extensions ? member(*extensions, "KHR_lights_punctual") : nullptr;
    if (!punctual) return;
    const Json& lights = punctual->at("lights");
    for (std::size_t i = 0; i < lights.size(); ++i)
      if (lights[i].at("type") == "spot" && !member(lights[i], "spot"))
        fail("/extensions/KHR_lights_punctual/lights/" + std::to_string(i),
             "missing required key \"spot\"");
  }

  void checkNodes() const {
    const Json* nodes = member(doc_, "nodes");
    if (!nodes) return;
    for (std::size_t i = 0; i < nodes->size(); ++i) {
      const Json& node = (*nodes)[i];
      // tinygltf would silently keep the matrix and drop the rest.
      if (member(node, "matrix") &&
          (member(node, "translation") || member(node, "rotation") || member(node, "scale")))
        fail("/nodes/" + std::to_string(i),
             "a node has either \"matrix\" or translation/rotation/scale, not both");
    }
  }

  const Json& doc_;
  const GltfDocumentContext& context_;
  std::vector<std::uint64_t> byteLength_;
};

}  // namespace

std::vector<std::string> checkGltfDocument(const nlohmann::json& document,
                                           const GltfDocumentContext& context) {
  DocumentCheck(document, context).run();
  return ignoredExtensionNotes(document, context.file);
}

}  // namespace covariant
