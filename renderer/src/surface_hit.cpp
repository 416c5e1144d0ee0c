#include "surface_hit.h"

#include <covariant/geometry/normal_map.h>
#include <covariant/geometry/shading_math.h>
#include <covariant/renderer/renderer.h>
#include <covariant/scenes/texture.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "uv_footprint.h"

namespace covariant {

namespace {

// A per-vertex attribute at the hit, by the hit's barycentrics.
template <typename T>
T interpolate(const std::vector<T>& values, const glm::uvec3& tri, const Hit& hit) {
  return (1.f - hit.u - hit.v) * values[tri.x] + hit.u * values[tri.y] + hit.v * values[tri.z];
}

// The eye and the rays through the next pixel right and down, in the instance's object space.
NeighbourRays neighbourRays(const PixelSample& sample, const InstanceTransforms& m) {
  const glm::dmat3 objectFromWorld(m.objectFromWorld);
  const PinholeCamera& camera = *sample.camera;
  const glm::dvec2 o = sample.offset;
  return {objectFromWorld * (camera.eye() - glm::dvec3(m.translation)),
          objectFromWorld * camera.directionThrough(sample.i, sample.j, o.x + 1.0, o.y),
          objectFromWorld * camera.directionThrough(sample.i, sample.j, o.x, o.y + 1.0)};
}

// The slot at the hit, filtered over the footprint of `sample`'s pixel (a point without a camera);
// at (0, 0) where the mesh lacks the slot's texture coordinates.
glm::vec3 lookupAtHit(const TriangleMesh& mesh, const TextureSlot& slot, const Hit& hit,
                      const InstanceTransforms& m, const PixelSample& sample,
                      const SurfacePoint& point) {
  if (!mesh.hasTexcoords(slot.texCoord)) return sampleTexture(slot, glm::vec2(0.f));
  const glm::vec2 uv =
      interpolate(mesh.texcoords[slot.texCoord], mesh.triangles[hit.primitive], hit);
  if (!sample.camera) return sampleTexture(slot, uv);
  return sampleTexture(slot, uv,
                       uvFootprint(mesh, hit.primitive, slot.texCoord, glm::dvec3(point.pObject),
                                   neighbourRays(sample, m)));
}

// What the material's textures and the vertex colour make of its albedo and emission (and, for
// metallic-roughness materials, of metallic, roughness and occlusion) at the hit: computed once
// here, so that every shading variant gets the same inputs.
void applyColors(const TriangleMesh& mesh, const Material& material, const Hit& hit,
                 const InstanceTransforms& m, const PixelSample& sample, SurfacePoint& point) {
  if (mesh.hasVertexColors())
    point.color = interpolate(mesh.colors, mesh.triangles[hit.primitive], hit);
  auto lookup = [&](const TextureSlot& slot) {
    return lookupAtHit(mesh, slot, hit, m, sample, point);
  };
  if (material.albedoTexture.texture) point.color *= lookup(material.albedoTexture);
  if (material.emissionTexture.texture) point.emissive = lookup(material.emissionTexture);
  if (material.metallicRoughnessTexture.texture) {
    const glm::vec3 texel = lookup(material.metallicRoughnessTexture);
    point.metallic = texel.b;
    point.roughness = texel.g;
  }
  if (material.occlusionTexture.texture)
    point.occlusion = 1.f + static_cast<float>(material.occlusionStrength) *
                                (lookup(material.occlusionTexture).r - 1.f);
}

// The interpolated tangent and the normal texture's tangent-space normal, once for every
// variant; nothing where the material has no normal map or the mesh no tangents.
void applyNormalMap(const TriangleMesh& mesh, const Material& material, const Hit& hit,
                    const InstanceTransforms& m, const PixelSample& sample, SurfacePoint& point) {
  if (!material.normalTexture.texture || !mesh.hasTangents()) return;
  const glm::vec4 t = interpolate(mesh.tangents, mesh.triangles[hit.primitive], hit);
  point.tObject = glm::vec4(glm::vec3(t), t.w < 0.f ? -1.f : 1.f);
  point.mapNormal =
      tangentSpaceNormal(lookupAtHit(mesh, material.normalTexture, hit, m, sample, point),
                         float(material.normalScale));
}

// The hit's position and normals (smooth where the mesh has vertex normals), without colours:
// all the AOVs need.
SurfacePoint surfaceGeometry(const Scene& scene, const std::vector<InstanceTransforms>& transforms,
                             const Ray& ray, const Hit& hit) {
  SurfacePoint point;
  point.instance = hit.instance;
  point.primitive = hit.primitive;
  const InstanceTransforms& m = transforms[hit.instance];
  const Prototype& prototype = scene.prototypes[scene.instances[hit.instance].prototype];
  point.pWorld = ray.origin + hit.t * ray.direction;
  point.from = ray.origin;
  point.pObject = objectFromWorldPoint(m.objectFromWorld, m.translation, point.pWorld);
  point.ngObject = hit.ngObject;
  point.nObject = hit.ngObject;
  if (prototype.kind != PrototypeKind::kTriangles) return point;
  const TriangleMesh& mesh = prototype.mesh;
  if (mesh.hasVertexNormals()) {
    const Normal3f n = interpolate(mesh.normals, mesh.triangles[hit.primitive], hit);
    if (lengthSquared(n) > 0.f) point.nObject = n;
  }
  return point;
}

}  // namespace

Hit refinedHit(const Scene& scene, const Ray& ray, const Hit& hit) {
  const Instance& instance = scene.instances[hit.instance];
  const Prototype& prototype = scene.prototypes[instance.prototype];
  if (prototype.kind != PrototypeKind::kTriangles) return hit;
  const glm::uvec3 tri = prototype.mesh.triangles[hit.primitive];
  const Affine& m = instance.worldFromObject;
  const glm::dvec3 p0 = m.applyPoint(glm::dvec3(prototype.mesh.positions[tri.x]));
  const glm::dvec3 e1 = m.applyPoint(glm::dvec3(prototype.mesh.positions[tri.y])) - p0;
  const glm::dvec3 e2 = m.applyPoint(glm::dvec3(prototype.mesh.positions[tri.z])) - p0;
  // Moller-Trumbore in double.
  const glm::dvec3 d(ray.direction), s = glm::dvec3(ray.origin) - p0;
  const glm::dvec3 pv = glm::cross(d, e2), qv = glm::cross(s, e1);
  const double det = glm::dot(e1, pv);
  if (!(std::abs(det) > 0.0)) return hit;
  const double u = glm::dot(s, pv) / det, v = glm::dot(d, qv) / det, t = glm::dot(e2, qv) / det;
  constexpr double kSlack = 1e-4;  // barycentric slack for hits on an edge
  if (!(u >= -kSlack && v >= -kSlack && u + v <= 1.0 + kSlack && t > 0.0)) return hit;
  Hit refined = hit;
  refined.u = static_cast<float>(u);
  refined.v = static_cast<float>(v);
  refined.t = static_cast<float>(t);
  return refined;
}

SurfacePoint surfacePoint(const Scene& scene, const std::vector<InstanceTransforms>& transforms,
                          const Ray& ray, const Hit& hit, const PixelSample& sample) {
  SurfacePoint point = surfaceGeometry(scene, transforms, ray, hit);
  const Instance& instance = scene.instances[hit.instance];
  const Prototype& prototype = scene.prototypes[instance.prototype];
  if (prototype.kind == PrototypeKind::kTriangles) {
    const Material& material = scene.materials[instance.material];
    applyColors(prototype.mesh, material, hit, transforms[hit.instance], sample, point);
    applyNormalMap(prototype.mesh, material, hit, transforms[hit.instance], sample, point);
  }
  return point;
}

glm::vec3 emissionTextureAt(const Scene& scene, std::uint32_t instance, std::uint32_t primitive,
                            const glm::vec2& barycentrics) {
  const Instance& inst = scene.instances[instance];
  const TextureSlot& slot = scene.materials[inst.material].emissionTexture;
  const Prototype& prototype = scene.prototypes[inst.prototype];
  if (!slot.texture || prototype.kind != PrototypeKind::kTriangles) return glm::vec3(1.f);
  Hit hit;
  hit.instance = instance;
  hit.primitive = primitive;
  hit.u = barycentrics.x;
  hit.v = barycentrics.y;
  // Without a camera the lookup is a point and reads neither the transforms nor the point.
  return lookupAtHit(prototype.mesh, slot, hit, InstanceTransforms{}, PixelSample{},
                     SurfacePoint{});
}

float faceTheViewer(SurfacePoint& point, const Normal3f& ngWorld, const glm::vec3& direction) {
  if (!(dot(ngWorld, direction) > 0.f)) return 1.f;
  point.nObject = -point.nObject;
  point.ngObject = -point.ngObject;
  point.tObject = -point.tObject;  // with N: n' = x T + y w (N x T) + z N turns round whole
  return -1.f;
}

namespace {

// The material's albedo (base colour) times the vertex colour and albedo texture at the hit.
glm::vec3 albedoAt(const Scene& scene, const std::vector<InstanceTransforms>& transforms,
                   const Ray& ray, const Hit& hit, const PixelSample& centre) {
  if (!hit.valid()) return glm::vec3(0.f);
  const Material& material = scene.materials[scene.instances[hit.instance].material];
  return glm::vec3(material.albedo) * surfacePoint(scene, transforms, ray, hit, centre).color;
}

}  // namespace

void writeAovs(const Scene& scene, const std::vector<InstanceTransforms>& transforms,
               const Ray& ray, const Hit& hit, unsigned aovs, std::vector<Image*>& images,
               const PixelSample& centre) {
  float values[16];
  float* aov = values;
  SurfacePoint point;
  Normal3f n, ng;
  if (hit.valid()) {
    point = surfaceGeometry(scene, transforms, ray, hit);
    const InstanceTransforms& m = transforms[hit.instance];
    n = normalWorldFromObject(m, point.nObject);
    ng = normalWorldFromObject(m, point.ngObject);
  }
  if (aovs & kAovNormal) aov = std::copy_n(&n.asVector().x, 3, aov);
  if (aovs & kAovGeometricNormal) aov = std::copy_n(&ng.asVector().x, 3, aov);
  if (aovs & kAovDepth) *aov++ = hit.valid() ? hit.t : std::numeric_limits<float>::infinity();
  if (aovs & kAovPosition) aov = std::copy_n(&point.pWorld.x, 3, aov);
  if (aovs & kAovInstance) *aov++ = hit.valid() ? float(hit.instance) : -1.f;
  if (aovs & kAovAlbedo) {
    const glm::vec3 albedo = albedoAt(scene, transforms, ray, hit, centre);
    aov = std::copy_n(&albedo.x, 3, aov);
  }
  for (Image* image : images)
    std::copy(values, aov, image->at(centre.i, centre.j) + kColourChannels);
}

}  // namespace covariant
