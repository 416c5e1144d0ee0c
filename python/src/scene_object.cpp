#include "scene_object.h"

#include <covariant/renderer/memory_budget.h>
#include <covariant/scenes/default_lighting.h>
#include <covariant/scenes/scene_entries.h>
#include <covariant/util/available_memory.h>
#include <covariant/util/input_error.h>
#include <covariant/util/nearest_name.h>

#include <pybind11/stl.h>

#include <algorithm>
#include <stdexcept>

#include "errors.h"
#include "json_value.h"
#include "scene_arrays.h"

namespace py = pybind11;

namespace covariant::python {

namespace {

template <class Items>
std::vector<std::string> namesOf(const Items& items) {
  std::vector<std::string> names;
  for (const auto& item : items) names.push_back(item.name);
  return names;
}

// "unknown material \"cly\" (did you mean \"clay\"?)"
[[noreturn]] void unknown(const char* argument, const char* what, const std::string& name,
                          const std::vector<std::string>& known) {
  throw InputError(argument,
                   std::string("unknown ") + what + " '" + name + "' " + nameHint(name, known));
}

// parse() of a dict entry, its errors located at the entry's pointer.
template <class Parse>
auto atEntry(Parse&& parse) {
  try {
    return parse();
  } catch (const InputError& e) {
    throw EntryError(e);
  }
}

py::list listOf(const glm::dvec3& v) {
  return py::cast(std::vector<double>{v.x, v.y, v.z});
}

}  // namespace

SceneObject::SceneObject() = default;

SceneObject::SceneObject(Scene scene) : scene_(std::move(scene)) {
  for (std::size_t i = 0; i < scene_.materials.size(); ++i)
    materials_.emplace(scene_.materials[i].name, static_cast<std::uint32_t>(i));
  for (std::size_t i = 0; i < scene_.prototypes.size(); ++i)
    meshes_.emplace(scene_.prototypes[i].name, static_cast<std::uint32_t>(i));
  calls_ = static_cast<std::uint32_t>(scene_.instanceSources.size());
}

SceneObject::Hold::Hold(SceneObject& scene) : scene_(scene) {
  if (scene_.holds_++ == 0)
    scene_.defaultLit_ = lightIfUnlit(
        scene_.scene_, scene_.scene_.path.empty() ? std::string("<arrays>") : scene_.scene_.path);
}

SceneObject::Hold::~Hold() {
  if (--scene_.holds_ > 0 || !scene_.defaultLit_) return;
  scene_.scene_.lights.pop_back();
  scene_.scene_.notes.pop_back();
  scene_.defaultLit_ = false;
}

void SceneObject::requireIdle() const {
  if (holds_) throw std::runtime_error("the scene is being rendered: change it afterwards");
}

std::uint32_t SceneObject::addMesh(const std::string& name, const py::handle& vertices,
                                   const py::handle& indices, const py::handle& normals,
                                   const py::handle& uvs, const py::handle& colors) {
  requireIdle();
  if (name.empty()) throw InputError("name", "a mesh name must not be empty");
  if (meshes_.count(name)) throw InputError("name", "a mesh named '" + name + "' exists");
  Prototype prototype;
  prototype.name = name;
  TriangleMesh& mesh = prototype.mesh;
  mesh.positions = readVec3s(vertices, "vertices");
  mesh.triangles = readTriangles(indices, mesh.positions.size(), "indices");
  auto perVertex = [&](const char* argument, std::size_t size) {
    if (size != mesh.positions.size())
      throw InputError(argument, "has " + std::to_string(size) + " rows for " +
                                     std::to_string(mesh.positions.size()) + " vertices");
  };
  if (!normals.is_none())
    perVertex("normals",
              (mesh.normals = normalsFromComponents(readVec3s(normals, "normals"))).size());
  for (std::size_t i = 0; i < mesh.normals.size(); ++i)
    if (lengthSquared(mesh.normals[i]) == 0.0f)
      throw InputError("normals[" + std::to_string(i) + "]", "a normal must not be zero");
  if (!uvs.is_none()) perVertex("uvs", (mesh.texcoords[0] = readVec2s(uvs, "uvs")).size());
  if (!colors.is_none()) perVertex("colors", (mesh.colors = readVec3s(colors, "colors")).size());
  prototype.skippedDegenerate = removeDegenerateTriangles(mesh);
  if (mesh.triangles.empty())
    throw InputError("indices", "the mesh has no triangles of non-zero area");
  const auto index = static_cast<std::uint32_t>(scene_.prototypes.size());
  scene_.prototypes.push_back(std::move(prototype));
  meshes_.emplace(name, index);
  return index;
}

std::uint32_t SceneObject::addMaterial(const std::string& name, const py::handle& entry) {
  requireIdle();
  if (name.empty()) throw InputError("name", "a material name must not be empty");
  if (materials_.count(name)) throw InputError("name", "a material named '" + name + "' exists");
  const std::string pointer = "/materials/" + pointerToken(name);
  Material material = atEntry([&] {
    return parseMaterialEntry(name, jsonText(entry, pointer), ".", loadLimitsForAvailableMemory());
  });
  const auto index = static_cast<std::uint32_t>(scene_.materials.size());
  scene_.materials.push_back(std::move(material));
  materials_.emplace(name, index);
  return index;
}

std::uint32_t SceneObject::addLight(const py::handle& entry) {
  requireIdle();
  const std::size_t index = scene_.lights.size();
  const std::string pointer = "/lights/" + std::to_string(index);
  Light light = atEntry([&] {
    return parseLightEntry(jsonText(entry, pointer), index, ".", loadLimitsForAvailableMemory(),
                           &scene_.warnings);
  });
  const auto isEnvironment = [](const Light& l) { return l.type == LightType::kEnvironment; };
  if (isEnvironment(light) &&
      std::any_of(scene_.lights.begin(), scene_.lights.end(), isEnvironment))
    throw InputError(pointer, "a scene has one environment light at most");
  scene_.lights.push_back(std::move(light));
  return static_cast<std::uint32_t>(index);
}

void SceneObject::setCamera(const py::handle& entry) {
  requireIdle();
  scene_.camera = atEntry([&] { return parseCameraEntry(jsonText(entry, "/camera")); });
}

py::dict SceneObject::camera() const {
  const Camera& c = scene_.camera;
  py::dict out;
  out["eye"] = listOf(c.eye);
  out["look_at"] = listOf(c.lookAt);
  out["up"] = listOf(c.up);
  out["fov_y_deg"] = c.fovYDeg;
  out["resolution"] = py::cast(std::vector<int>{c.width, c.height});
  return out;
}

void SceneObject::setBackground(const py::handle& colour) {
  requireIdle();
  if (colour.is_none())
    scene_.background.reset();
  else
    scene_.background =
        atEntry([&] { return parseBackgroundEntry(jsonText(colour, "/background")); });
}

py::object SceneObject::background() const {
  return scene_.background ? py::object(listOf(*scene_.background)) : py::object(py::none());
}

std::uint32_t SceneObject::meshIndex(const py::handle& mesh) const {
  if (py::isinstance<py::str>(mesh)) {
    const std::string name = mesh.cast<std::string>();
    const auto it = meshes_.find(name);
    if (it == meshes_.end()) unknown("mesh", "mesh", name, namesOf(scene_.prototypes));
    return it->second;
  }
  if (!py::isinstance<py::int_>(mesh))
    throw InputError("mesh", "expected a mesh name or index, got " +
                                 std::string(py::str(py::type::of(mesh).attr("__name__"))));
  const long long index = mesh.cast<long long>();
  if (index < 0 || static_cast<std::size_t>(index) >= scene_.prototypes.size())
    throw InputError("mesh", "mesh index " + std::to_string(index) +
                                 " is out of range: the scene has " +
                                 std::to_string(scene_.prototypes.size()) + " meshes");
  return static_cast<std::uint32_t>(index);
}

// A material by name; "default" (default_material.h's grey diffuse, as in a scene file) is added
// when first used unless the scene has its own.
std::uint32_t SceneObject::materialIndex(const std::string& name) {
  const auto it = materials_.find(name);
  if (it != materials_.end()) return it->second;
  if (name != "default") unknown("material", "material", name, namesOf(scene_.materials));
  return addMaterial(name, py::dict());
}

void SceneObject::addNames(const py::handle& names, std::uint32_t first, std::size_t count) {
  if (names.is_none()) return;
  if (!py::isinstance<py::sequence>(names) || py::isinstance<py::str>(names))
    throw InputError("names", "expected a list of strings");
  const auto list = py::reinterpret_borrow<py::sequence>(names);
  if (list.size() != count)
    throw InputError("names", "has " + std::to_string(list.size()) + " names for " +
                                  std::to_string(count) + " instances");
  std::vector<InstanceName> added(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::string where = "names[" + std::to_string(i) + "]";
    if (!py::isinstance<py::str>(list[i])) throw InputError(where, "expected a string");
    added[i] = {first + static_cast<std::uint32_t>(i), first + static_cast<std::uint32_t>(i) + 1,
                InstanceName::kNoParent, list[i].cast<std::string>()};
    if (added[i].name.empty()) throw InputError(where, "a name must not be empty");
  }
  scene_.instanceNames.insert(scene_.instanceNames.end(), added.begin(), added.end());
}

py::tuple SceneObject::addInstances(const py::handle& mesh, const py::handle& matrices,
                                    const py::handle& material, const py::handle& names) {
  requireIdle();
  const std::uint32_t prototype = meshIndex(mesh);
  const LoadLimits limits;
  const std::size_t count = matrixCount(matrices, "matrices"), first = scene_.instances.size();
  if (count > limits.maxInstances - std::min(limits.maxInstances, first))
    throw ResourceError("add_instances: the scene would hold more than " +
                        std::to_string(limits.maxInstances) + " instances");
  requireMemory(count * sizeof(Instance) + estimateInstanceTraceBytes(count),
                "add_instances: the " + std::to_string(count) + " instances");
  const bool one = py::isinstance<py::str>(material) || material.is_none();
  const std::uint32_t shared =
      one ? materialIndex(material.is_none() ? "default" : material.cast<std::string>()) : 0;
  const std::vector<std::uint32_t> materialOf =
      one ? std::vector<std::uint32_t>()
          : readMaterialIndices(material, count, scene_.materials.size(), "material");
  // One source per call: its instances read "add_instances#2 matrices[12]" in messages.
  const auto source = static_cast<std::uint32_t>(scene_.instanceSources.size());
  scene_.instances.resize(first + count);
  try {
    readMatrices(matrices, "matrices", [&](std::size_t i, const Affine& m) {
      std::string problem = transformProblem(m, limits, "the matrix");
      scene_.instances[first + i] = {prototype, one ? shared : materialOf[i], source,
                                     static_cast<std::uint32_t>(i), m};
      return problem;
    });
    addNames(names, static_cast<std::uint32_t>(first), count);
  } catch (...) {
    scene_.instances.resize(first);  // nothing is added
    throw;
  }
  scene_.instanceSources.push_back(
      {"add_instances#" + std::to_string(calls_++) + " matrices", "[", "]"});
  return py::make_tuple(first, first + count);
}

namespace {

void bindSceneProperties(py::class_<SceneObject>& scene) {
  scene
      .def_property("camera", &SceneObject::camera, &SceneObject::setCamera,
                    "The camera as a dict with the keys of a scene file's \"camera\": eye,\n"
                    "look_at, up, fov_y_deg, resolution. Assigning checks it as the loader does.")
      .def_property("background", &SceneObject::background, &SceneObject::setBackground,
                    "The colour of rays that hit nothing, [r, g, b], or None (black, and the\n"
                    "alpha channel alone says so).")
      .def_property_readonly(
          "instance_count", [](const SceneObject& s) { return s.scene().instances.size(); },
          "The number of leaf instances.")
      .def_property_readonly(
          "mesh_count", [](const SceneObject& s) { return s.scene().prototypes.size(); },
          "The number of meshes (prototypes).")
      .def_property_readonly(
          "meshes", [](const SceneObject& s) { return namesOf(s.scene().prototypes); },
          "The meshes' names, by index.")
      .def_property_readonly(
          "materials", [](const SceneObject& s) { return namesOf(s.scene().materials); },
          "The materials' names, by index.")
      .def_property_readonly(
          "light_count", [](const SceneObject& s) { return s.scene().lights.size(); },
          "The number of lights.")
      .def_property_readonly(
          "path", [](const SceneObject& s) { return s.scene().path; },
          "The file the scene was loaded from; empty for a scene built from arrays.")
      .def_property_readonly(
          "warnings", [](const SceneObject& s) { return s.scene().warnings; },
          "What the loader accepted but does not render as written, one message each.")
      .def("__repr__", [](const SceneObject& s) {
        return "<covariant.Scene " + std::to_string(s.scene().prototypes.size()) + " meshes, " +
               std::to_string(s.scene().instances.size()) + " instances>";
      });
}

}  // namespace

void bindScene(py::module_& m) {
  py::class_<SceneObject> scene(
      m, "Scene",
      "A scene: loaded by covariant.load(path) or built here from numpy arrays\n"
      "and dicts with the keys of the scene format (docs/scene-format.md).");
  scene.def(py::init<>(), "An empty scene with the scene format's default camera.")
      .def("add_mesh", &SceneObject::addMesh, py::arg("name"), py::kw_only(), py::arg("vertices"),
           py::arg("indices"), py::arg("normals") = py::none(), py::arg("uvs") = py::none(),
           py::arg("colors") = py::none(),
           "Adds a triangle mesh and returns its index. vertices: (V, 3) float32 or float64;\n"
           "indices: (T, 3) int32, int64, uint32 or uint64, counter-clockwise seen from\n"
           "outside; normals: None (flat) or (V, 3) per-vertex normals; uvs: None or (V, 2)\n"
           "texture coordinates; colors: None or (V, 3) linear RGB that multiply the albedo.\n"
           "Zero-area triangles are dropped. Arrays must be C-contiguous.")
      .def("add_material", &SceneObject::addMaterial, py::arg("name"), py::arg("material"),
           "Adds a material from a dict with the keys of a scene file's \"materials\" entry\n"
           "({'type': 'diffuse', 'albedo': [r, g, b]}, phong's 'specular' and 'shininess',\n"
           "'albedo_texture' relative to the current folder) and returns its index. Errors\n"
           "are InputError at /materials/NAME/KEY.")
      .def("add_light", &SceneObject::addLight, py::arg("light"),
           "Adds a light from a dict with the keys of a scene file's \"lights\" entry\n"
           "(directional, point, spot, ambient or environment, whose 'file' is relative to\n"
           "the current folder) and returns its index. A scene may hold one environment.")
      .def("add_instances", &SceneObject::addInstances, py::arg("mesh"), py::kw_only(),
           py::arg("matrices"), py::arg("material") = py::none(), py::arg("names") = py::none(),
           "Adds one instance of the mesh (a name or an index) per matrix and returns the\n"
           "indices as (first, end). matrices: an (N, 3, 4) or (N, 4, 4) float64 C-contiguous\n"
           "array of row-major world_from_object maps [A t], checked as a scene file's\n"
           "(finite, not singular or nearly so); material: a name (None: 'default'), an index,\n"
           "or an (N,) integer array of indices; names: None or N strings, the instances'\n"
           "names in messages and reports.");
  bindSceneProperties(scene);
}

}  // namespace covariant::python
