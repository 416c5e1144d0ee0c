#include "gltf_file.h"

#include <covariant/util/file_source.h>
#include <covariant/util/input_error.h>
#include <covariant/util/input_file.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <system_error>

#include "gltf_document_check.h"
#include "gltf_uri.h"
#include "json_document.h"

namespace covariant {

namespace {

namespace fs = std::filesystem;

constexpr std::uint32_t kChunkJson = 0x4E4F534A;  // "JSON", little-endian
constexpr std::uint32_t kChunkBin = 0x004E4942;   // "BIN\0"
constexpr std::size_t kGlbHeaderBytes = 12, kChunkHeaderBytes = 8;

// What the tinygltf file-system callbacks may touch.
struct FsContext {
  fs::path folder;  // canonical
  std::uint64_t maxFileBytes;
};

std::uint32_t readU32(const std::string& bytes, std::size_t offset) {
  std::uint32_t value = 0;
  for (int k = 3; k >= 0; --k)
    value = value << 8 | static_cast<unsigned char>(bytes[offset + static_cast<std::size_t>(k)]);
  return value;
}

void appendU32(std::string& out, std::uint32_t value) {
  for (int k = 0; k < 4; ++k) out += static_cast<char>((value >> (8 * k)) & 0xFF);
}

// Reads a whole file if it is a regular file within the size cap; `error` says why not.
bool readCapped(const fs::path& path, std::uint64_t maxBytes, std::string& bytes,
                std::string& error) {
  FileSource& files = fileSource();
  const FileStatus status = files.status(path.string());
  if (!status.exists) {
    error = "no such file";
    return false;
  }
  if (!status.regular) {
    error = "not a regular file";
    return false;
  }
  if (!status.size) {
    error = "cannot read its size";
    return false;
  }
  if (*status.size > maxBytes) {
    error = "the file has " + std::to_string(*status.size) + " bytes, more than the limit of " +
            std::to_string(maxBytes);
    return false;
  }
  try {
    bytes = files.read(path.string(), maxBytes);
  } catch (const InputError& e) {
    error = e.what() + (e.location().empty() ? 0 : e.location().size() + 2);
    return false;
  } catch (const ResourceError& e) {
    error = e.what();
    return false;
  }
  return true;
}

// The JSON and BIN chunks of a GLB container; the container is checked completely, so that
// tinygltf later only sees a container built here.
struct GlbChunks {
  std::string json;
  std::string bin;
};

GlbChunks splitGlb(const std::string& bytes, const std::string& file) {
  auto fail = [&file](const std::string& message) -> void {
    throw InputError(file, "invalid GLB: " + message);
  };
  const std::size_t size = bytes.size();
  if (size < kGlbHeaderBytes)
    fail("the file has " + std::to_string(size) + " bytes, fewer than the 12-byte header");
  if (bytes.compare(0, 4, "glTF") != 0) fail("the file does not start with the magic \"glTF\"");
  const std::uint32_t version = readU32(bytes, 4), length = readU32(bytes, 8);
  if (version != 2)
    fail("container version " + std::to_string(version) + " is not supported (expected 2)");
  if (length != size)
    fail("the header's length field says " + std::to_string(length) + " bytes but the file has " +
         std::to_string(size));
  if (size < kGlbHeaderBytes + kChunkHeaderBytes) fail("there is no JSON chunk");
  const std::uint32_t jsonLength = readU32(bytes, 12);
  if (readU32(bytes, 16) != kChunkJson) fail("the first chunk is not of type JSON");
  const std::size_t jsonStart = kGlbHeaderBytes + kChunkHeaderBytes;
  if (jsonLength > size - jsonStart)
    fail("the JSON chunk's length field says " + std::to_string(jsonLength) +
         " bytes, past the end of the file");
  GlbChunks chunks;
  chunks.json = bytes.substr(jsonStart, jsonLength);
  const std::size_t next = jsonStart + jsonLength;
  if (next == size) return chunks;
  if (size - next < kChunkHeaderBytes)
    fail(std::to_string(size - next) + " stray bytes after the JSON chunk");
  const std::uint32_t binLength = readU32(bytes, next);
  // A second chunk of another type is an extension chunk: ignored, as the spec says.
  if (readU32(bytes, next + 4) != kChunkBin) return chunks;
  if (binLength > size - next - kChunkHeaderBytes)
    fail("the BIN chunk's length field says " + std::to_string(binLength) +
         " bytes, past the end of the file");
  chunks.bin = bytes.substr(next + kChunkHeaderBytes, binLength);
  return chunks;
}

// Both chunks padded to 4 bytes, as tinygltf insists.
std::string buildGlb(std::string json, std::string bin, const std::string& file) {
  while (json.size() % 4) json += ' ';
  while (bin.size() % 4) bin += '\0';
  const std::uint64_t total = kGlbHeaderBytes + kChunkHeaderBytes + json.size() +
                              (bin.empty() ? 0 : kChunkHeaderBytes + bin.size());
  if (total > std::numeric_limits<std::uint32_t>::max())
    throw InputError(file, "the model is too large for a GLB container (4 GiB)");
  std::string out = "glTF";
  appendU32(out, 2);
  appendU32(out, static_cast<std::uint32_t>(total));
  appendU32(out, static_cast<std::uint32_t>(json.size()));
  appendU32(out, kChunkJson);
  out += json;
  if (!bin.empty()) {
    appendU32(out, static_cast<std::uint32_t>(bin.size()));
    appendU32(out, kChunkBin);
    out += bin;
  }
  return out;
}

// --- tinygltf callbacks: no shell expansion, nothing outside the folder, nothing written.

bool fileExists(const std::string& path, void* user) {
  const auto& context = *static_cast<const FsContext*>(user);
  const std::optional<fs::path> inside = resolveInside(context.folder, path);
  return inside && fileSource().status(inside->string()).regular;
}

std::string expandNothing(const std::string& path, void*) {
  return path;
}

bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                   void* user) {
  const auto& context = *static_cast<const FsContext*>(user);
  const std::optional<fs::path> inside = resolveInside(context.folder, path);
  if (!inside) {
    if (err) *err = "refusing a path outside the model's folder";
    return false;
  }
  std::string bytes, error;
  if (!readCapped(*inside, context.maxFileBytes, bytes, error)) {
    if (err) *err = error;
    return false;
  }
  out->assign(bytes.begin(), bytes.end());
  return true;
}

bool refuseWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "the importer never writes files";
  return false;
}

// tinygltf hands over each image's encoded bytes (a data URI decoded, a file read through the
// callbacks above, a buffer view); they are kept undecoded in `image`, and the importer decodes
// only the images its materials use (texture_image.h).
bool keepEncodedImage(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
  image->image.assign(bytes, bytes + size);
  image->width = image->height = -1;  // not decoded
  return true;
}

std::string trimmed(std::string text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  return text;
}

// The model's folder, resolved: every file the model names must lie inside it.
fs::path modelFolder(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  const std::optional<std::string> canonical =
      fileSource().canonical(parent.empty() ? std::string(".") : parent.string());
  if (!canonical) throw InputError(path, "cannot resolve the model's folder");
  return *canonical;
}

// tinygltf's parse of the checked document, reading files inside `folder` only.
tinygltf::Model parseWithTinygltf(std::string json, std::string bin, bool binary,
                                  const std::string& path, const fs::path& folder,
                                  const GltfLimits& limits) {
  FsContext fsContext{folder, limits.maxFileBytes};
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks(
      tinygltf::FsCallbacks{&fileExists, &expandNothing, &readWholeFile, &refuseWrite, &fsContext});
  loader.SetImageLoader(&keepEncodedImage, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  if (binary) {
    const std::string glb = buildGlb(std::move(json), std::move(bin), path);
    ok = loader.LoadBinaryFromMemory(&model, &err, &warn,
                                     reinterpret_cast<const unsigned char*>(glb.data()),
                                     static_cast<unsigned int>(glb.size()), folder.string());
  } else {
    if (json.size() > std::numeric_limits<unsigned int>::max())
      throw InputError(path, "the JSON document is too large");
    ok = loader.LoadASCIIFromString(&model, &err, &warn, json.data(),
                                    static_cast<unsigned int>(json.size()), folder.string());
  }
  if (!ok) throw InputError(path, "tinygltf: " + trimmed(err));
  return model;
}

// The decoded sizes, after the fact, against the lengths checked before.
void checkDecodedBuffers(const tinygltf::Model& model, const std::vector<std::uint64_t>& lengths,
                         const std::string& path, const GltfLimits& limits) {
  if (model.buffers.size() != lengths.size())
    throw InputError(path + ": /buffers", "tinygltf read " + std::to_string(model.buffers.size()) +
                                              " buffers, the file declares " +
                                              std::to_string(lengths.size()));
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    const std::size_t size = model.buffers[i].data.size();
    if (size != lengths[i] || size > limits.maxBufferBytes)
      throw InputError(path + ": /buffers/" + std::to_string(i),
                       "decoded to " + std::to_string(size) + " bytes, byteLength is " +
                           std::to_string(lengths[i]));
  }
}

}  // namespace

tinygltf::Model readGltfModel(const std::string& path, const GltfLimits& limits,
                              std::uint64_t memoryBudget, std::vector<std::string>& notes) {
  std::string bytes, error;
  if (!readCapped(path, limits.maxFileBytes, bytes, error)) throw InputError(path, error);
  const fs::path folder = modelFolder(path);

  const bool binary = fileExtension(path) == ".glb" || bytes.compare(0, 4, "glTF") == 0;
  GlbChunks chunks;
  if (binary)
    chunks = splitGlb(bytes, path);
  else
    chunks.json = std::move(bytes);

  nlohmann::json document = parseJsonDocument<nlohmann::json>(
      chunks.json, path, binary ? "in the GLB's JSON chunk: " : "");
  const std::uint64_t fileBytes = binary ? bytes.size() : chunks.json.size();
  notes = checkGltfDocument(document, GltfDocumentContext{path, folder, binary, chunks.bin.size(),
                                                          limits, fileBytes, memoryBudget});
  for (const char* ignored : {"animations", "skins"}) document.erase(ignored);

  std::vector<std::uint64_t> byteLengths;
  if (const auto it = document.find("buffers"); it != document.end())
    for (const auto& buffer : *it)
      byteLengths.push_back(buffer.at("byteLength").get<std::uint64_t>());
  std::string json = document.dump();
  document = nlohmann::json();  // the data URIs are large; do not hold two copies longer

  tinygltf::Model model =
      parseWithTinygltf(std::move(json), std::move(chunks.bin), binary, path, folder, limits);
  checkDecodedBuffers(model, byteLengths, path, limits);
  return model;
}

}  // namespace covariant
