#pragma once

// Checks a glTF JSON document before tinygltf sees it. tinygltf reads buffers (files and data
// URIs) while it parses and silently drops or defaults properties of the wrong type, so what
// it would read, and every reference the importer follows, is checked here with a JSON pointer.

#include <covariant/scenes/gltf_loader.h>

#include <cstdint>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace covariant {

struct GltfDocumentContext {
  std::string file;                 // for messages
  std::filesystem::path folder;     // canonical folder of the model; buffer files must be inside
  bool binary = false;              // a .glb: buffer 0 may use the BIN chunk
  std::uint64_t binChunkBytes = 0;  // 0: no BIN chunk
  GltfLimits limits;
  std::uint64_t fileBytes = 0;                                             // of the .gltf/.glb
  std::uint64_t memoryBudget = std::numeric_limits<std::uint64_t>::max();  // LoadLimits::maxBytes
};

// Throws InputError "FILE: /pointer" for: nesting deeper than limits.maxJsonDepth; a missing or
// non-2.x asset version; unsupported required extensions; buffers that are too large, whose
// data URI is malformed or of the wrong size, or whose file URI is not a relative path inside
// the model's folder, is missing, or has the wrong size; buffer views outside their buffer;
// and every index reference (node, mesh, accessor, material, camera, light) of the wrong type
// or out of range, plus node transforms of the wrong shape. Throws ResourceError when the
// declared buffers, by estimate, need more memory than context.memoryBudget. Returns a note
// "FILE: /extensionsUsed/N: ..." for each extension used (not required) that the importer ignores.
std::vector<std::string> checkGltfDocument(const nlohmann::json& document,
                                           const GltfDocumentContext& context);

}  // namespace covariant
