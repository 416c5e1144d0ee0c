#include "area_lights.h"

#include <covariant/geometry/brdf_sampling.h>
#include <covariant/geometry/light_sampling.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace covariant {

namespace {

// The world corners of triangle `primitive`, in the order flattenScene bakes them: a mirror
// (det A < 0) swaps the last two, so that the instanced and the baked scene map the same
// barycentrics to the same world point. `swapped` says whether they were.
void worldCorners(const Instance& instance, const TriangleMesh& mesh, std::uint32_t primitive,
                  glm::dvec3 (&p)[3], bool& swapped) {
  glm::uvec3 tri = mesh.triangles[primitive];
  swapped = glm::determinant(instance.worldFromObject.A) < 0.0;
  if (swapped) std::swap(tri.y, tri.z);
  for (int k = 0; k < 3; ++k)
    p[k] = instance.worldFromObject.applyPoint(glm::dvec3(mesh.positions[tri[k]]));
}

}  // namespace

AreaLights::AreaLights(const Scene& scene) : scene_(scene) {
  std::vector<float> power;
  double total = 0.0;
  for (std::uint32_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& instance = scene.instances[i];
    const Material& material = scene.materials[instance.material];
    const double lum = relativeLuminance(material.emission);
    const Prototype& prototype = scene.prototypes[instance.prototype];
    // Unlit materials show no emission; analytic spheres glow where seen but are no lights.
    if (!(lum > 0.0) || material.unlit || prototype.kind != PrototypeKind::kTriangles) continue;
    std::vector<float> areas(prototype.mesh.triangles.size());
    double area = 0.0;
    for (std::uint32_t t = 0; t < areas.size(); ++t) {
      glm::dvec3 p[3];
      bool swapped;
      worldCorners(instance, prototype.mesh, t, p, swapped);
      const double a = triangleArea(p[0], p[1], p[2]);
      areas[t] = static_cast<float>(a);
      area += a;
    }
    if (!(area > 0.0)) continue;
    emitters_.push_back({i, static_cast<float>(lum), PiecewiseConstant1D(std::move(areas))});
    power.push_back(static_cast<float>(area * lum));
    total += area * lum;
  }
  if (emitters_.empty()) return;
  power_ = PiecewiseConstant1D(power);
  // p_A = (A_i lum_i / total) (1 / A_i): the same at every point of an emitter.
  for (Emitter& e : emitters_) e.areaPdf = static_cast<float>(double(e.areaPdf) / total);
}

AreaLights::Point AreaLights::point(const Emitter& emitter, std::uint32_t primitive,
                                    const glm::dvec2& b) const {
  const Instance& instance = scene_.instances[emitter.instance];
  const TriangleMesh& mesh = scene_.prototypes[instance.prototype].mesh;
  glm::dvec3 p[3];
  bool swapped;
  worldCorners(instance, mesh, primitive, p, swapped);
  Point out;
  out.instance = emitter.instance;
  out.primitive = primitive;
  out.position = (1.0 - b.x - b.y) * p[0] + b.x * p[1] + b.y * p[2];
  // The baked winding is outward (flattenScene), so is the cross product of its corners.
  out.normal = glm::vec3(glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0])));
  out.barycentrics = swapped ? glm::vec2(b.y, b.x) : glm::vec2(b);
  out.areaPdf = emitter.areaPdf;
  return out;
}

AreaLights::Point AreaLights::sample(double select, const glm::dvec2& u) const {
  const PiecewiseConstant1D::DiscreteSample e = power_.sampleDiscrete(select);
  const Emitter& emitter = emitters_[e.bin];
  const PiecewiseConstant1D::DiscreteSample t = emitter.triangles.sampleDiscrete(e.uRemapped);
  return point(emitter, static_cast<std::uint32_t>(t.bin), uniformTriangleBarycentrics(u));
}

const AreaLights::Emitter* AreaLights::find(std::uint32_t instance) const {
  const auto it =
      std::lower_bound(emitters_.begin(), emitters_.end(), instance,
                       [](const Emitter& e, std::uint32_t i) { return e.instance < i; });
  return it != emitters_.end() && it->instance == instance ? &*it : nullptr;
}

AreaLights::Point AreaLights::at(std::uint32_t instance, std::uint32_t primitive,
                                 const glm::vec2& barycentrics) const {
  const Emitter* emitter = find(instance);
  if (!emitter) return Point{};
  const Instance& inst = scene_.instances[instance];
  // The caller's barycentrics are the prototype's; point() takes them in baked order.
  const bool swapped = glm::determinant(inst.worldFromObject.A) < 0.0;
  const glm::dvec2 b =
      swapped ? glm::dvec2(barycentrics.y, barycentrics.x) : glm::dvec2(barycentrics);
  return point(*emitter, primitive, b);
}

}  // namespace covariant
