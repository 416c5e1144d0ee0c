#include <covariant/bench/gltf_grid.h>

#include <covariant/geometry/shapes.h>
#include <covariant/scenes/instance_grid.h>

#include <fstream>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace covariant {

namespace {

using Json = nlohmann::ordered_json;

Json xyzw(const glm::dquat& q) {
  return {q.x, q.y, q.z, q.w};
}

Json xyz(const glm::dvec3& v) {
  return {v.x, v.y, v.z};
}

// Appends `values` to the buffer and returns its accessor (one buffer view each).
template <typename Vector>
std::size_t addAccessor(Json& gltf, std::string& buffer, const std::vector<Vector>& values,
                        const char* type, int componentType) {
  const std::size_t offset = buffer.size(), bytes = values.size() * sizeof(Vector);
  buffer.append(reinterpret_cast<const char*>(values.data()), bytes);
  gltf["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}});
  Json accessor = {{"bufferView", gltf["bufferViews"].size() - 1},
                   {"componentType", componentType},
                   {"count", values.size() * (componentType == 5125 ? 3 : 1)},
                   {"type", type}};
  gltf["accessors"].push_back(accessor);
  return gltf["accessors"].size() - 1;
}

// Appends `mesh` as a glTF mesh of one primitive with material `material` (its NORMAL only
// where it has vertex normals: glTF shades a primitive without them flat, as covariant does).
void addMesh(Json& gltf, std::string& buffer, const TriangleMesh& mesh, std::size_t material) {
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const glm::vec3& p : mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const std::size_t positions = addAccessor(gltf, buffer, mesh.positions, "VEC3", 5126);
  gltf["accessors"][positions]["min"] = {lo.x, lo.y, lo.z};
  gltf["accessors"][positions]["max"] = {hi.x, hi.y, hi.z};
  Json attributes = {{"POSITION", positions}};
  if (!mesh.normals.empty())
    attributes["NORMAL"] = addAccessor(gltf, buffer, mesh.normals, "VEC3", 5126);
  const std::size_t indices = addAccessor(gltf, buffer, mesh.triangles, "SCALAR", 5125);
  gltf["meshes"].push_back(
      {{"primitives",
        {{{"attributes", attributes}, {"indices", indices}, {"material", material}}}}});
}

Json dielectric(const std::string& name, const glm::dvec3& color, double roughness) {
  return {{"name", name},
          {"pbrMetallicRoughness",
           {{"baseColorFactor", {color.r, color.g, color.b, 1.0}},
            {"metallicFactor", 0.0},
            {"roughnessFactor", roughness}}}};
}

// Mesh 0, the grid's sphere in the grid's colour, and mesh 1, the ground: a square 4 times as wide
// as the grid's cube, 0.05 of its side below it, on which the grid casts its shadow and from which
// light bounces back into the grid.
void addMeshes(Json& gltf, std::string& buffer, const Scene& grid) {
  const Material& m = grid.materials.front();
  gltf["materials"] = {dielectric(m.name, m.albedo, 0.5),
                       dielectric("ground", glm::dvec3(kGridGroundAlbedo), 1.0)};
  addMesh(gltf, buffer, grid.prototypes.front().mesh, 0);
  TriangleMesh ground = makePlane();
  for (glm::vec3& p : ground.positions) p *= float(2.0 * kInstanceGridExtent);
  addMesh(gltf, buffer, ground, 1);
  gltf["nodes"].push_back(
      {{"name", "ground"}, {"translation", {0.0, -0.55 * kInstanceGridExtent, 0.0}}, {"mesh", 1}});
}

// The camera and the directional light, each a node looking down its -z.
void addCameraAndLight(Json& gltf, const Scene& grid) {
  const Camera& c = grid.camera;
  gltf["cameras"] = {{{"type", "perspective"},
                      {"perspective",
                       {{"yfov", glm::radians(c.fovYDeg)},
                        {"aspectRatio", double(c.width) / c.height},
                        {"znear", 0.01}}}}};
  const glm::dquat look = glm::quatLookAtRH(glm::normalize(c.lookAt - c.eye), c.up);
  gltf["nodes"].push_back(
      {{"name", "camera"}, {"camera", 0}, {"translation", xyz(c.eye)}, {"rotation", xyzw(look)}});
  const Light& key = grid.lights.front();
  if (key.type != LightType::kDirectional) throw std::logic_error("the grid's key light");
  gltf["extensionsUsed"] = {"KHR_lights_punctual"};
  gltf["extensions"]["KHR_lights_punctual"]["lights"] = {
      {{"type", "directional"},
       {"color", xyz(key.color)},
       {"intensity", key.intensity * kLuxPerLightIntensity}}};
  const glm::dquat aim = glm::dquat(glm::dvec3(0, 0, -1), glm::normalize(key.direction));
  gltf["nodes"].push_back({{"name", "key light"},
                           {"rotation", xyzw(aim)},
                           {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
}

}  // namespace

void writeAnisotropicGridGltf(std::size_t count, int width, int height,
                              const std::filesystem::path& file, std::size_t asNodes) {
  const Scene grid = makeInstanceGrid(count, GridTransform::kAnisotropic, 1, 24, width, height);
  const std::vector<AnisotropicFactors> factors = anisotropicGridFactors(count, 1);
  Json gltf = {{"asset", {{"version", "2.0"}, {"generator", "covariant bench"}}}, {"scene", 0}};
  std::string buffer;
  addCameraAndLight(gltf, grid);
  addMeshes(gltf, buffer, grid);
  Json roots = {0, 1, 2};
  for (std::size_t k = 0; k < std::min(count, asNodes); ++k) {
    const AnisotropicFactors& f = factors[k];
    const std::size_t node = gltf["nodes"].size();
    roots.push_back(node);
    gltf["nodes"].push_back({{"translation", xyz(grid.instances[k].worldFromObject.t)},
                             {"rotation", xyzw(f.r)},
                             {"scale", xyz(f.s)},
                             {"children", {node + 1}}});
    gltf["nodes"].push_back({{"rotation", xyzw(glm::conjugate(f.q))}, {"mesh", 0}});
  }
  gltf["scenes"] = {{{"nodes", roots}}};
  std::filesystem::path bin = file;
  bin.replace_extension(".bin");
  gltf["buffers"] = {{{"uri", bin.filename().string()}, {"byteLength", buffer.size()}}};
  std::ofstream(bin, std::ios::binary) << buffer;
  std::ofstream(file) << gltf.dump();
}

void writeAnisotropicGridRecords(std::size_t count, std::size_t first,
                                 const std::filesystem::path& file) {
  const Scene grid = makeInstanceGrid(count, GridTransform::kAnisotropic, 1, 24);
  const std::vector<AnisotropicFactors> factors = anisotropicGridFactors(count, 1);
  std::vector<double> records;
  records.reserve((count - std::min(first, count)) * 14);
  for (std::size_t k = first; k < count; ++k) {
    const glm::dvec3& t = grid.instances[k].worldFromObject.t;
    const AnisotropicFactors& f = factors[k];
    records.insert(records.end(), {t.x, t.y, t.z, f.r.x, f.r.y, f.r.z, f.r.w, f.s.x, f.s.y, f.s.z,
                                   f.q.x, f.q.y, f.q.z, f.q.w});
  }
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(records.data()),
             std::streamsize(records.size() * sizeof(double)));
}

}  // namespace covariant
