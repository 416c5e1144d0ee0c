#include "load_estimates.h"

#include <covariant/scenes/format_bytes.h>

#include <covariant/scenes/file_source.h>
#include <covariant/scenes/input_error.h>

#include <filesystem>
#include <iterator>
#include <limits>
#include <sstream>
#include <system_error>

#include "json_document.h"

namespace covariant {

namespace {

std::uint64_t saturatingAdd(std::uint64_t a, std::uint64_t b) {
  return a > std::numeric_limits<std::uint64_t>::max() - b
             ? std::numeric_limits<std::uint64_t>::max()
             : a + b;
}

}  // namespace

// A container costs a heap block and a slot, a member or element its slot with the vectors'
// growth slack, a string its own block.
std::uint64_t estimateDocumentBytes(const std::string& text) {
  std::uint64_t containers = 0, members = 0, elements = 0, quotes = 0;
  for (const char c : text) {
    containers += c == '{' || c == '[';
    members += c == ':';
    elements += c == ',';
    quotes += c == '"';
  }
  return text.size() + 64 * containers + 96 * members + 32 * elements + 24 * quotes;
}

// Positions, normals and texture coordinates (32 bytes a vertex), indices (12 a triangle),
// doubled for the vectors' growth; an OBJ file about ten times its size (the text, tinyobjloader's
// copy and attributes, the mesh).
std::uint64_t estimateMeshBytes(const MeshSpec& spec) {
  auto grid = [](std::uint64_t across, std::uint64_t down) {
    return 2 * ((across + 1) * (down + 1) * 32 + 2 * across * down * 12);
  };
  switch (spec.source) {
    case MeshSource::kSphere:
      return grid(std::uint64_t(spec.around), std::uint64_t(spec.down));
    case MeshSource::kBezierPatch:
      return grid(std::uint64_t(spec.resolution), std::uint64_t(spec.resolution));
    case MeshSource::kFile:
      return fileSource().status(spec.file).size.value_or(0) * 10;
    default:
      return 4096;  // cube, plane, analytic sphere; glTF imports have their own GltfLimits
  }
}

void LoadBudget::commit(std::uint64_t bytes, const std::string& pointer, const std::string& what) {
  committed_ = saturatingAdd(committed_, bytes);
  if (committed_ > maxBytes_)
    throw ResourceError(locationOf(file_, pointer) + ": " + what + " needs about " +
                        formatBytes(committed_) + " in all, more than the " +
                        formatBytes(maxBytes_) + " available");
}

}  // namespace covariant
