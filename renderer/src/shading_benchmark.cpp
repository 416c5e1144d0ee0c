#include <covariant/renderer/shading_benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <stdexcept>

namespace covariant {

namespace {

class EveryLightVisible final : public LightVisibility {
 public:
  bool visible(std::size_t) override { return true; }
};

}  // namespace

std::vector<SurfacePoint> sampleSurfacePoints(const Scene& scene,
                                              const std::vector<InstanceTransforms>& transforms,
                                              std::size_t count, std::uint64_t seed) {
  std::vector<std::uint32_t> candidates;
  for (std::uint32_t i = 0; i < scene.instances.size(); ++i) {
    const Prototype& prototype = scene.prototypes[scene.instances[i].prototype];
    if (prototype.kind == PrototypeKind::kAnalyticSphere || prototype.mesh.triangleCount() > 0)
      candidates.push_back(i);
  }
  if (candidates.empty())
    throw std::invalid_argument("sampleSurfacePoints: the scene has no surface");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> unit(0.f, 1.f);
  std::normal_distribution<float> normal(0.f, 1.f);
  std::vector<SurfacePoint> points(count);
  for (SurfacePoint& point : points) {
    point.instance = candidates[rng() % candidates.size()];
    const Prototype& prototype = scene.prototypes[scene.instances[point.instance].prototype];
    if (prototype.kind == PrototypeKind::kAnalyticSphere) {
      glm::vec3 p(normal(rng), normal(rng), normal(rng));
      p = glm::length(p) > 1e-3f ? glm::normalize(p) : glm::vec3(0.f, 1.f, 0.f);
      point.pObject = point.nObject = point.ngObject = p;
    } else {
      const TriangleMesh& mesh = prototype.mesh;
      point.primitive = static_cast<std::uint32_t>(rng() % mesh.triangleCount());
      const glm::uvec3 tri = mesh.triangles[point.primitive];
      float u = unit(rng), v = unit(rng);
      if (u + v > 1.f) u = 1.f - u, v = 1.f - v;
      const float w = 1.f - u - v;
      point.pObject =
          w * mesh.positions[tri.x] + u * mesh.positions[tri.y] + v * mesh.positions[tri.z];
      point.ngObject = glm::vec3(faceNormal(mesh, point.primitive));
      point.nObject = mesh.hasVertexNormals() ? w * mesh.normals[tri.x] + u * mesh.normals[tri.y] +
                                                    v * mesh.normals[tri.z]
                                              : point.ngObject;
    }
    const InstanceTransforms& m = transforms[point.instance];
    point.pWorld = m.worldFromObject * point.pObject + m.translation;
  }
  return points;
}

std::vector<ShadingTiming> timeShading(const ShadingContext& context,
                                       const std::vector<SurfacePoint>& points,
                                       const std::vector<const ShadingVariantInfo*>& variants,
                                       int repetitions) {
  if (points.empty() || repetitions < 1)
    throw std::invalid_argument("timeShading: needs points and at least one repetition");
  std::vector<std::unique_ptr<ShadingVariant>> shaders;
  for (const ShadingVariantInfo* info : variants) shaders.push_back(info->create(context));
  std::vector<std::vector<double>> nanoseconds(variants.size());
  EveryLightVisible visibility;
  volatile float sink = 0.f;  // keeps the shading from being optimised away
  for (int r = 0; r < repetitions; ++r)
    for (std::size_t v = 0; v < shaders.size(); ++v) {
      glm::vec3 sum(0.f);
      const auto start = std::chrono::steady_clock::now();
      for (const SurfacePoint& point : points) sum += shaders[v]->shade(point, visibility);
      const auto stop = std::chrono::steady_clock::now();
      sink = sink + sum.r + sum.g + sum.b;
      nanoseconds[v].push_back(std::chrono::duration<double, std::nano>(stop - start).count() /
                               double(points.size()));
    }
  std::vector<ShadingTiming> rows;
  for (std::size_t v = 0; v < variants.size(); ++v) {
    std::vector<double>& t = nanoseconds[v];
    std::sort(t.begin(), t.end());
    ShadingTiming row;
    row.name = variants[v]->name;
    const std::size_t n = t.size();
    row.medianNsPerSample = n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
    row.minNsPerSample = t.front();
    row.maxNsPerSample = t.back();
    row.repetitions = repetitions;
    row.samples = points.size();
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace covariant
