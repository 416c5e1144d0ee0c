#include <covariant/renderer/memory_budget.h>

#include <covariant/renderer/embree_scene.h>
#include <covariant/renderer/instance_transforms.h>
#include <covariant/scenes/scene.h>

#include <algorithm>
#include <limits>
#include <string>

namespace covariant {

namespace {

constexpr std::uint64_t kUnlimited = std::numeric_limits<std::uint64_t>::max();

// Measured with Embree 3.13 on x86-64 (peak RSS over scenes of 10^5..10^6 cubes and spheres of
// 10^4..10^6 triangles), rounded up: an instance costs its geometry object, build primitive and
// BVH share; a triangle its BVH leaf share, index and padded vertex buffers.
constexpr double kEmbreeBytesPerInstance = 450.0;
// An instance of an instance array (kInstanceArrayThreshold instances and more) is one user
// primitive: its build reference and BVH share. Measured as peak RSS of 10^6 minus 10^3
// glTF instances less the scene's and the records' bytes (about 115), rounded up.
constexpr double kEmbreeBytesPerArrayInstance = 160.0;
constexpr double kEmbreeBytesPerTriangle = 100.0;
constexpr double kEmbreeBytesPerVertex = 16.0;
// A flattened instance is a whole Embree triangle geometry plus a baked Prototype.
constexpr double kEmbreeBytesPerGeometry = 1000.0;
constexpr double kPrototypeBytes = sizeof(Prototype) + 64.0;

std::uint64_t saturate(double bytes) {
  return bytes >= 1.8e19 ? kUnlimited : static_cast<std::uint64_t>(bytes);
}

}  // namespace

std::uint64_t estimateInstanceTraceBytes(std::size_t instances) {
  const double embree =
      instances >= kInstanceArrayThreshold ? kEmbreeBytesPerArrayInstance : kEmbreeBytesPerInstance;
  return saturate(double(instances) * (sizeof(InstanceTransforms) + embree));
}

std::uint64_t estimateTracedSceneBytes(const Scene& scene, bool flattened) {
  if (!flattened) {
    double bytes = double(estimateInstanceTraceBytes(scene.instances.size()));
    for (const Prototype& p : scene.prototypes)
      bytes += static_cast<double>(p.mesh.triangles.size()) * kEmbreeBytesPerTriangle +
               static_cast<double>(p.mesh.positions.size()) * kEmbreeBytesPerVertex;
    return saturate(bytes);
  }
  // The records, and the baked mesh (positions, normals, tangents, indices) and its Embree
  // geometry, for every instance.
  double bytes = double(scene.instances.size()) * sizeof(InstanceTransforms);
  for (const Instance& instance : scene.instances) {
    const TriangleMesh& mesh = scene.prototypes[instance.prototype].mesh;
    const double triangles = static_cast<double>(mesh.triangles.size());
    const double vertices = static_cast<double>(mesh.positions.size());
    const double normals = static_cast<double>(mesh.normals.size());
    const double tangents = static_cast<double>(mesh.tangents.size());  // normal-mapped meshes
    bytes += kPrototypeBytes + sizeof(Instance) + kEmbreeBytesPerGeometry +
             triangles * (sizeof(glm::uvec3) + kEmbreeBytesPerTriangle) +
             vertices * (sizeof(glm::vec3) + kEmbreeBytesPerVertex) + normals * sizeof(glm::vec3) +
             tangents * sizeof(glm::vec4);
  }
  return saturate(bytes);
}

std::uint64_t estimateImageBytes(int width, int height, std::size_t channels, std::size_t images) {
  const double pixels = double(std::max(width, 0)) * double(std::max(height, 0));
  return saturate(pixels * double(channels) * sizeof(float) * double(images + 1));
}

LoadLimits loadLimitsForAvailableMemory() {
  LoadLimits limits;
  limits.maxBytes = availableMemoryBytes();
  return limits;
}

}  // namespace covariant
