#pragma once

// The bench's instanced grid as a glTF 2.0 file, for renderers that read glTF (Blender's importer
// and Cycles in the `cycles` section).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <glm/vec3.hpp>

namespace covariant {

// The ground's albedo in the file (a rough dielectric: metallic 0, roughness 1).
inline constexpr double kGridGroundAlbedo = 0.8;
// The uniform sky the `cycles` section lights the file with in both renderers (glTF has no
// environment light): radiance per channel.
inline const glm::dvec3 kGridSkyRadiance{0.25, 0.3, 0.4};

// Writes makeInstanceGrid(count, kAnisotropic, 1, 24, width, height) as `file` (.gltf) and its
// buffer beside it (same name, .bin): the sphere mesh once, each instance as a node T R S holding
// a node Q^T with the mesh (its linear part R S Q^T exactly, shear included), the grid's camera,
// its directional light (KHR_lights_punctual, in lux), a glTF material of the grid's colour
// (metallic 0, roughness 0.5), and a ground under the grid (a square node of its own, 4 times the
// grid's width, of albedo kGridGroundAlbedo) that makes light bounce. The grid's ambient light has
// no glTF counterpart and is left out. Only the first `asNodes` instances are written as nodes
// (the rest: writeAnisotropicGridRecords), the mesh, camera and light are those of `count`.
void writeAnisotropicGridGltf(std::size_t count, int width, int height,
                              const std::filesystem::path& file, std::size_t asNodes = SIZE_MAX);

// The instances [first, count) of the same grid as records for Blender's geometry nodes
// (blender/cycles_import.py: add_factored_instances): per instance 14 little-endian float64, the
// translation, R as a quaternion (x, y, z, w), the scales S and Q (x, y, z, w), in glTF's axes.
void writeAnisotropicGridRecords(std::size_t count, std::size_t first,
                                 const std::filesystem::path& file);

}  // namespace covariant
