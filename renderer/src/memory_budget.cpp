#include <covariant/renderer/memory_budget.h>

#include <covariant/renderer/embree_scene.h>
#include <covariant/renderer/instance_transforms.h>
#include <covariant/scenes/input_error.h>
#include <covariant/scenes/scene.h>

#include <sys/resource.h>
#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <fstream>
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

// First number of a one-line file such as /sys/fs/cgroup/memory.max ("max" reads as none).
bool readNumber(const char* path, std::uint64_t& value) {
  std::ifstream in(path);
  unsigned long long x = 0;
  if (!(in >> x)) return false;
  value = x;
  return true;
}

std::uint64_t memAvailable() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  unsigned long long kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit)
    if (key == "MemAvailable:") return static_cast<std::uint64_t>(kib) * 1024u;
  const long pages = sysconf(_SC_AVPHYS_PAGES), size = sysconf(_SC_PAGESIZE);
  if (pages > 0 && size > 0)
    return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(size);
  return kUnlimited;
}

std::uint64_t addressSpaceHeadroom() {
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return kUnlimited;
  std::uint64_t pages = 0;
  std::ifstream statm("/proc/self/statm");  // first field: virtual size in pages
  unsigned long long vm = 0;
  if (statm >> vm) pages = vm;
  const std::uint64_t used = pages * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
  return limit.rlim_cur > used ? limit.rlim_cur - used : 0;
}

// Inside a container the own cgroup is mounted at the root (cgroup namespaces); v2, then v1.
std::uint64_t cgroupHeadroom() {
  std::uint64_t max = 0, current = 0;
  if ((readNumber("/sys/fs/cgroup/memory.max", max) &&
       readNumber("/sys/fs/cgroup/memory.current", current)) ||
      (readNumber("/sys/fs/cgroup/memory/memory.limit_in_bytes", max) &&
       readNumber("/sys/fs/cgroup/memory/memory.usage_in_bytes", current)))
    return max > current ? max - current : 0;
  return kUnlimited;  // no limit file, or "max"
}

}  // namespace

std::uint64_t availableMemoryBytes() {
  return std::min({memAvailable(), addressSpaceHeadroom(), cgroupHeadroom()});
}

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

void requireMemory(std::uint64_t bytes, const std::string& what, std::uint64_t available) {
  if (bytes <= available) return;
  throw ResourceError(what + " needs about " + formatBytes(bytes) + ", more than the " +
                      formatBytes(available) + " available");
}

void requireMemory(std::uint64_t bytes, const std::string& what) {
  requireMemory(bytes, what, availableMemoryBytes());
}

LoadLimits loadLimitsForAvailableMemory() {
  LoadLimits limits;
  limits.maxBytes = availableMemoryBytes();
  return limits;
}

}  // namespace covariant
