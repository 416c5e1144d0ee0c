#include "surface_hit.h"

#include <covariant/geometry/shading_math.h>
#include <covariant/renderer/renderer.h>
#include <covariant/scenes/texture.h>

#include <algorithm>
#include <limits>

namespace covariant {

namespace {

// A per-vertex attribute at the hit, by the hit's barycentrics.
template <typename T>
T interpolate(const std::vector<T>& values, const glm::uvec3& tri, const Hit& hit) {
  return (1.f - hit.u - hit.v) * values[tri.x] + hit.u * values[tri.y] + hit.v * values[tri.z];
}

// What the material's textures and the vertex colour make of its albedo and emission at the
// hit: computed once here, so that every shading variant gets the same albedo.
void applyColors(const TriangleMesh& mesh, const Material& material, const Hit& hit,
                 SurfacePoint& point) {
  const glm::uvec3 tri = mesh.triangles[hit.primitive];
  if (mesh.hasVertexColors()) point.color = interpolate(mesh.colors, tri, hit);
  auto uv = [&](const TextureSlot& slot) {
    return mesh.hasTexcoords(slot.texCoord) ? interpolate(mesh.texcoords[slot.texCoord], tri, hit)
                                            : glm::vec2(0.f);
  };
  if (material.albedoTexture.texture)
    point.color *= sampleTexture(material.albedoTexture, uv(material.albedoTexture));
  if (material.emissionTexture.texture)
    point.emissive = sampleTexture(material.emissionTexture, uv(material.emissionTexture));
}

}  // namespace

SurfacePoint surfacePoint(const Scene& scene, const std::vector<InstanceTransforms>& transforms,
                          const Ray& ray, const Hit& hit) {
  SurfacePoint point;
  point.instance = hit.instance;
  point.primitive = hit.primitive;
  const InstanceTransforms& m = transforms[hit.instance];
  const Instance& instance = scene.instances[hit.instance];
  const Prototype& prototype = scene.prototypes[instance.prototype];
  point.pWorld = ray.origin + hit.t * ray.direction;
  point.pObject = objectFromWorldPoint(m.objectFromWorld, m.translation, point.pWorld);
  point.ngObject = hit.ngObject;
  point.nObject = hit.ngObject;
  if (prototype.kind != PrototypeKind::kTriangles) return point;
  const TriangleMesh& mesh = prototype.mesh;
  if (mesh.hasVertexNormals()) {
    const glm::vec3 n = interpolate(mesh.normals, mesh.triangles[hit.primitive], hit);
    if (glm::dot(n, n) > 0.f) point.nObject = n;
  }
  applyColors(mesh, scene.materials[instance.material], hit, point);
  return point;
}

float faceTheViewer(SurfacePoint& point, const glm::vec3& ngWorld, const glm::vec3& direction) {
  if (!(glm::dot(ngWorld, direction) > 0.f)) return 1.f;
  point.nObject = -point.nObject;
  point.ngObject = -point.ngObject;
  return -1.f;
}

void writeAovs(const Scene& scene, const std::vector<InstanceTransforms>& transforms,
               const Ray& ray, const Hit& hit, unsigned aovs, std::vector<Image*>& images, int i,
               int j) {
  float values[16];
  float* aov = values;
  SurfacePoint point;
  glm::vec3 n(0.f), ng(0.f);
  if (hit.valid()) {
    point = surfacePoint(scene, transforms, ray, hit);
    const InstanceTransforms& m = transforms[hit.instance];
    n = normalWorldFromObject(m, point.nObject);
    ng = normalWorldFromObject(m, point.ngObject);
  }
  if (aovs & kAovNormal) aov = std::copy_n(&n.x, 3, aov);
  if (aovs & kAovGeometricNormal) aov = std::copy_n(&ng.x, 3, aov);
  if (aovs & kAovDepth) *aov++ = hit.valid() ? hit.t : std::numeric_limits<float>::infinity();
  if (aovs & kAovPosition) aov = std::copy_n(&point.pWorld.x, 3, aov);
  if (aovs & kAovInstance) *aov++ = hit.valid() ? float(hit.instance) : -1.f;
  for (Image* image : images) std::copy(values, aov, image->at(i, j) + kColourChannels);
}

}  // namespace covariant
