#pragma once

// covariant.Scene: a library Scene, loaded from a file or built from numpy arrays and dicts that
// the scene loader's own entry parsers check (scene_entries.h).

#include <covariant/scenes/scene.h>
#include <covariant/scenes/scene_loader.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <unordered_map>

namespace covariant::python {

class SceneObject {
 public:
  SceneObject();
  explicit SceneObject(Scene scene);

  std::uint32_t addMesh(const std::string& name, const pybind11::handle& vertices,
                        const pybind11::handle& indices, const pybind11::handle& normals,
                        const pybind11::handle& uvs, const pybind11::handle& colors);
  std::uint32_t addMaterial(const std::string& name, const pybind11::handle& entry);
  std::uint32_t addLight(const pybind11::handle& entry);
  // -> (first, end): the instances' indices.
  pybind11::tuple addInstances(const pybind11::handle& mesh, const pybind11::handle& matrices,
                               const pybind11::handle& material, const pybind11::handle& names);

  void setCamera(const pybind11::handle& entry);
  pybind11::dict camera() const;
  void setBackground(const pybind11::handle& colour);
  pybind11::object background() const;

  const Scene& scene() const { return scene_; }
  // A render or validate holds the scene; changing it meanwhile is a RuntimeError. While held,
  // a scene without lights and emitters is lit as a scene file would be (default_lighting.h):
  // the first hold adds the grey environment, the last takes it away again, so that a light
  // added later is the scene's only one, as in a file.
  class Hold {
   public:
    explicit Hold(SceneObject& scene);
    ~Hold();
    Hold(const Hold&) = delete;
    Hold& operator=(const Hold&) = delete;

   private:
    SceneObject& scene_;
  };

 private:
  void requireIdle() const;
  std::uint32_t meshIndex(const pybind11::handle& mesh) const;
  std::uint32_t materialIndex(const std::string& name);
  void addNames(const pybind11::handle& names, std::uint32_t first, std::size_t count);

  Scene scene_;
  std::unordered_map<std::string, std::uint32_t> materials_, meshes_;
  std::uint32_t calls_ = 0;  // add_instances calls so far: each is one InstanceSource
  int holds_ = 0;
  bool defaultLit_ = false;  // holds_ > 0 and the grey environment added by the first
};

void bindScene(pybind11::module_& module);

}  // namespace covariant::python
