#include <covariant/scenes/scene.h>

#include <covariant/geometry/normal_matrix.h>
#include <covariant/scenes/default_lighting.h>
#include <covariant/util/input_error.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <sstream>
#include <utility>

namespace covariant {

bool lightIfUnlit(Scene& scene, const std::string& where) {
  if (!scene.lights.empty()) return false;
  for (const Material& material : scene.materials)
    if (material.emission != glm::dvec3(0.0)) return false;
  Light grey;
  grey.type = LightType::kEnvironment;
  grey.color = glm::dvec3(kDefaultEnvironmentRadiance);
  scene.lights.push_back(grey);
  std::ostringstream radiance;
  radiance << kDefaultEnvironmentRadiance;
  scene.notes.push_back(where + ": the scene has no lights, so it is lit by a uniform grey " +
                        "environment of radiance " + radiance.str() +
                        " (docs/scene-format.md, Lights)");
  return true;
}

CameraFrame cameraFrame(const Camera& camera) {
  const glm::dvec3 f = glm::normalize(camera.lookAt - camera.eye);
  const glm::dvec3 r = glm::normalize(glm::cross(f, camera.up));
  return {f, r, glm::cross(r, f)};
}

std::size_t Scene::trianglesUnique() const {
  std::size_t total = 0;
  for (const Prototype& prototype : prototypes) total += prototype.mesh.triangleCount();
  return total;
}

std::size_t Scene::trianglesInstanced() const {
  std::size_t total = 0;
  for (const Instance& instance : instances)
    total += prototypes[instance.prototype].mesh.triangleCount();
  return total;
}

std::string Scene::pointerOf(std::size_t instance) const {
  return instancePointer(instanceSources, instances[instance]);
}

std::string Scene::nameOf(std::size_t instance) const {
  // The last entry starting at or before the instance; the named entries nest, so whatever holds
  // the instance is that entry or one of its enclosing groups.
  const auto after =
      std::upper_bound(instanceNames.begin(), instanceNames.end(), instance,
                       [](std::size_t i, const InstanceName& entry) { return i < entry.first; });
  std::uint32_t k = after == instanceNames.begin()
                        ? InstanceName::kNoParent
                        : static_cast<std::uint32_t>(after - instanceNames.begin() - 1);
  while (k != InstanceName::kNoParent && instance >= instanceNames[k].end)
    k = instanceNames[k].parent;
  std::string names;
  for (; k != InstanceName::kNoParent; k = instanceNames[k].parent)
    names = instanceNames[k].name + (names.empty() ? "" : " > ") + names;
  return names;
}

std::string Scene::describeInstance(std::size_t instance) const {
  std::string pointer = pointerOf(instance);
  if (pointer.empty()) pointer = "#" + std::to_string(instance);
  const std::string names = nameOf(instance);
  return names.empty() ? pointer : pointer + " \"" + names + "\"";
}

std::string instancePointer(const std::vector<InstanceSource>& sources, const Instance& instance) {
  if (instance.source >= sources.size()) return std::string();
  const InstanceSource& source = sources[instance.source];
  if (instance.element == Instance::kNoElement) return source.prefix + source.suffix;
  return source.prefix + source.glue + std::to_string(instance.element) + source.suffix;
}

Bounds3 worldBounds(const Scene& scene) {
  std::vector<Bounds3> objectBounds;
  objectBounds.reserve(scene.prototypes.size());
  for (const Prototype& prototype : scene.prototypes)
    objectBounds.push_back(prototype.kind == PrototypeKind::kAnalyticSphere
                               ? Bounds3{glm::dvec3(-1.0), glm::dvec3(1.0)}
                               : bounds(prototype.mesh));
  Bounds3 world;
  for (const Instance& instance : scene.instances) {
    const Bounds3& box = objectBounds[instance.prototype];
    if (box.empty()) continue;
    for (int k = 0; k < 8; ++k)
      world.extend(instance.worldFromObject.applyPoint(glm::dvec3(
          k & 1 ? box.hi.x : box.lo.x, k & 2 ? box.hi.y : box.lo.y, k & 4 ? box.hi.z : box.lo.z)));
  }
  return world;
}

namespace {

TriangleMesh bake(const TriangleMesh& mesh, const Affine& m) {
  TriangleMesh out;
  out.positions.reserve(mesh.positions.size());
  for (const glm::vec3& p : mesh.positions) out.positions.emplace_back(m.applyPoint(glm::dvec3(p)));
  // Normals are covectors: A^{-T} keeps them outward. They stay unnormalised so that
  // barycentric interpolation in world space equals interpolating in object space and mapping
  // afterwards (the map is linear; a per-vertex normalisation would change the weights).
  const glm::dmat3 normalMatrix = inverseTranspose(m.A);
  out.normals.reserve(mesh.normals.size());
  for (const Normal3f& n : mesh.normals)
    out.normals.emplace_back(mapNormal(normalMatrix, Normal3d(n)));
  out.colors = mesh.colors;
  // Tangents are vectors: A T. The bitangent w (N x T) of the baked mesh is computed from the
  // baked normal and tangent, whose cross product det A turns round: w takes sign(det A).
  const float handedness = glm::determinant(m.A) < 0.0 ? -1.f : 1.f;
  out.tangents.reserve(mesh.tangents.size());
  for (const glm::vec4& t : mesh.tangents)
    out.tangents.emplace_back(glm::vec3(m.A * glm::dvec3(glm::vec3(t))), handedness * t.w);
  for (int set = 0; set < 2; ++set) out.texcoords[set] = mesh.texcoords[set];
  out.triangles = mesh.triangles;
  // A mirror flips the winding; swapping two corners makes world winding outward again.
  if (glm::determinant(m.A) < 0.0)
    for (glm::uvec3& tri : out.triangles) std::swap(tri.y, tri.z);
  return out;
}

}  // namespace

Scene flattenScene(const Scene& scene) {
  Scene flat;
  flat.path = scene.path;
  flat.camera = scene.camera;
  flat.lights = scene.lights;
  flat.materials = scene.materials;
  flat.instanceSources = scene.instanceSources;
  flat.instanceNames = scene.instanceNames;
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> sharedSphere(scene.prototypes.size(), kNone);
  try {
    flat.instances.reserve(scene.instances.size());
    for (const Instance& instance : scene.instances) {
      const Prototype& prototype = scene.prototypes[instance.prototype];
      Instance out = instance;
      if (prototype.kind == PrototypeKind::kAnalyticSphere) {
        // Cannot be baked: one shared prototype, the instance keeps its matrix.
        std::uint32_t& shared = sharedSphere[instance.prototype];
        if (shared == kNone) {
          shared = static_cast<std::uint32_t>(flat.prototypes.size());
          flat.prototypes.push_back(prototype);
        }
        out.prototype = shared;
      } else {
        Prototype baked;
        baked.name = prototype.name;
        baked.kind = prototype.kind;
        baked.skippedDegenerate = prototype.skippedDegenerate;
        baked.mesh = bake(prototype.mesh, instance.worldFromObject);
        out.prototype = static_cast<std::uint32_t>(flat.prototypes.size());
        out.worldFromObject = Affine{};
        flat.prototypes.push_back(std::move(baked));
      }
      flat.instances.push_back(std::move(out));
    }
  } catch (const std::bad_alloc&) {
    throw ResourceError("out of memory flattening " + std::to_string(scene.instances.size()) +
                        " instances (" + std::to_string(scene.trianglesInstanced()) +
                        " triangles)");
  }
  return flat;
}

void generateMissingTangents(Scene& scene) {
  std::vector<int> set(scene.prototypes.size(), -1);
  for (const Instance& instance : scene.instances) {
    const TextureSlot& slot = scene.materials[instance.material].normalTexture;
    if (slot.texture) set[instance.prototype] = slot.texCoord;
  }
  for (std::size_t p = 0; p < scene.prototypes.size(); ++p) {
    TriangleMesh& mesh = scene.prototypes[p].mesh;
    if (set[p] >= 0 && scene.prototypes[p].kind == PrototypeKind::kTriangles && !mesh.hasTangents())
      generateTangents(mesh, set[p]);
  }
}

const Light* environmentOf(const Scene& scene) {
  for (const Light& light : scene.lights)
    if (light.type == LightType::kEnvironment) return &light;
  return nullptr;
}

}  // namespace covariant
