#include <covariant/scenes/scene_file.h>

#include <covariant/scenes/gltf_loader.h>
#include <covariant/util/input_error.h>

#include <ostream>

namespace covariant {

Scene loadAnyScene(const std::string& path, const LoadLimits& limits,
                   const SceneFileOptions& options) {
  Scene scene;
  if (isGltfPath(path)) {
    scene = loadGltfScene(path, limits, {}, options.gltfScene);
  } else {
    if (options.gltfScene >= 0)
      throw InputError(path, "not a glTF file: it has no glTF scenes to choose from");
    scene = loadScene(path, limits);
  }
  if (options.warnings)
    for (const std::string& warning : scene.warnings)
      *options.warnings << "warning: " << warning << "\n";
  if (options.warnings)
    for (const std::string& note : scene.notes) *options.warnings << "note: " << note << "\n";
  return scene;
}

}  // namespace covariant
