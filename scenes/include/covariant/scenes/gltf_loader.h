#pragma once

// glTF 2.0 import (.gltf with embedded or external buffers, .glb), through tinygltf.
//
// - The node hierarchy of the file's default scene (else scene 0; without scenes, every node
//   that has no parent) is flattened depth-first, in the order written, into leaf instances
//   whose worldFromObject is the composed node matrix (`matrix`, or T * R * S).
// - One prototype per mesh primitive: a primitive has one material, and an instance has one,
//   so a mesh with several primitives becomes several prototypes. A mesh that several nodes
//   draw is still one prototype per primitive.
// - EXT_mesh_gpu_instancing: one instance per TRANSLATION/ROTATION/SCALE entry, with the
//   matrix world * T_k * R_k * S_k; the node's children are not instanced.
// - Mirrors (det < 0) need nothing special: glTF says the winding flips with the determinant,
//   and the renderer maps object-space normals by the inverse transpose, which keeps them
//   outward, so a mirrored node is lit exactly like its unmirrored twin.
// - Materials: baseColorFactor (rgb) as the diffuse albedo, times the COLOR_0 vertex colours
//   (FLOAT or normalized UNSIGNED_BYTE/SHORT) at the hit; emissiveFactor (times
//   KHR_materials_emissive_strength) as emission, with baseColorTexture and emissiveTexture
//   (gltf_material.h); a primitive without a material gets a grey diffuse "default". Other
//   textures, skins, animations and morph targets are ignored.
// - Normals: NORMAL when present (smooth), else flat (geometric normals).
// - Primitive modes 4 (triangles), 5 (strip, alternating winding) and 6 (fan), indexed or not;
//   points and lines (modes 0-3) are skipped with one warning per primitive, and a scene left
//   with nothing to draw is an error. Vertices after the last whole triangle are skipped with a
//   warning.
// - The document is checked against the glTF 2.0 JSON schema first (gltf_schema_table.cpp):
//   every property's type and range, used or not. Extensions the importer ignores get a note.
// - A node `matrix` with shear (the spec forbids it) is used as written, with a warning.
// - Accessors may be sparse; KHR_mesh_quantization allows integer positions and normals.
// - A node whose scale has a zero component is hidden, with its subtree (exporters hide nodes
//   this way); any other singular or extreme matrix is an error, as in scene files.
//
// Every error is an InputError located "FILE: /json/pointer" naming the offending element
// (`/nodes/4/matrix`, `/accessors/2`), "FILE:LINE:COL" for JSON syntax, or "FILE" for a broken
// GLB container. Buffer URIs are never shell-expanded; they must be relative paths that stay
// inside the model's folder, and every accessor read is bounds-checked.

#include <covariant/scenes/scene.h>
#include <covariant/scenes/scene_loader.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace covariant {

// Caps on what a (possibly hostile) glTF file can make the importer read or allocate.
struct GltfLimits {
  std::uint64_t maxFileBytes = std::uint64_t{1} << 31;    // the .gltf/.glb and each .bin file
  std::uint64_t maxBufferBytes = std::uint64_t{1} << 31;  // each buffer, decoded
  std::uint64_t maxTotalBufferBytes = std::uint64_t{1} << 32;
  std::size_t maxJsonDepth = 64;                     // tinygltf parses "extras" recursively
  std::uint64_t maxImagePixels = kMaxTexturePixels;  // each texture, width * height
};

// One glTF scene, flattened. Instance matrices are relative to the glTF scene root; instance
// prototype and material indices point into `prototypes` and `materials`.
struct GltfImport {
  std::vector<Prototype> prototypes;
  std::vector<Material> materials;
  std::vector<Instance> instances;  // depth-first; their source names the node, e.g. "/nodes/3"
  std::vector<InstanceSource> instanceSources;  // one per node that draws a mesh
  std::vector<InstanceName> instanceNames;      // the nodes' names, over their subtrees' instances
  std::optional<Camera> camera;                 // the first perspective camera, depth-first
  std::vector<Light> lights;          // KHR_lights_punctual; spot lights become point lights
  std::vector<std::string> warnings;  // "FILE: /pointer: ..." for what is not rendered as written
  std::vector<std::string> notes;     // "FILE: /extensionsUsed/N: ..." for ignored extensions
};

// True for the extensions .gltf and .glb, in any case.
bool isGltfPath(const std::string& path);

// `sceneIndex` picks one of the file's scenes; -1 takes the default (see above). A scene that
// does not exist is an InputError located at the file.
GltfImport importGltf(const std::string& path, const LoadLimits& limits = {},
                      const GltfLimits& gltfLimits = {}, int sceneIndex = -1);

// A renderable Scene from a glTF file: its camera and lights when it has them; otherwise a
// camera that frames the world-space bounds of every instance (from a fixed diagonal, far
// enough back that the bounding sphere fits the field of view) and a directional key light
// from above the camera's left shoulder plus a dim ambient light.
Scene loadGltfScene(const std::string& path, const LoadLimits& limits = {},
                    const GltfLimits& gltfLimits = {}, int sceneIndex = -1);

}  // namespace covariant
