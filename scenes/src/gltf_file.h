#pragma once

// Reading a .gltf/.glb into a tinygltf::Model without trusting it: the GLB container is parsed
// and checked here, the JSON is checked (gltf_document_check.h) and stripped of the parts the
// importer ignores (animations, skins); images reach the importer as their encoded bytes
// (Image::image, width -1), and tinygltf gets file-system callbacks that never expand paths and
// never leave the model's folder.

#include <covariant/scenes/gltf_loader.h>

#include <tiny_gltf.h>
#include <cstdint>
#include <string>
#include <vector>

namespace covariant {

// Throws InputError located "FILE", "FILE:LINE:COL" (JSON syntax) or "FILE: /pointer", and
// ResourceError when loading would need more than `memoryBudget` bytes (LoadLimits::maxBytes).
// Appends to `notes` one line per extension the file uses that the importer ignores.
tinygltf::Model readGltfModel(const std::string& path, const GltfLimits& limits,
                              std::uint64_t memoryBudget, std::vector<std::string>& notes);

}  // namespace covariant
