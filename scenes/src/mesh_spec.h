#pragma once

// The scene format's "meshes" entries: what each asks for (parseMesh), and the prototype it
// builds (buildPrototype) once some instance uses it.

#include <covariant/scenes/scene.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>

#include "json_node.h"

namespace covariant {

// kFile is an OBJ file; a kGltf entry is a whole glTF scene, expanded into instances.
enum class MeshSource { kCube, kSphere, kPlane, kBezierPatch, kEllipsoidExact, kFile, kGltf };

struct MeshSpec {
  std::string name;
  std::string pointer;
  MeshSource source = MeshSource::kCube;
  int around = 64, down = 32;
  std::array<glm::dvec3, 16> controlPoints{};
  int resolution = 16;
  std::string file;  // resolved against the scene's folder
};

// A mesh entry named `name`; a relative "file" resolves against `folder`.
MeshSpec parseMesh(const std::string& name, const JsonNode& node,
                   const std::filesystem::path& folder);

// Every source but kGltf (whose prototypes come from its import). `file` is the scene file, for
// messages; `maxFileBytes` caps what an OBJ file may hold (input_file.h).
Prototype buildPrototype(const MeshSpec& spec, const std::string& file, std::uint64_t maxFileBytes);

}  // namespace covariant
