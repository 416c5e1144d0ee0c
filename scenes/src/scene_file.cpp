#include <covariant/scenes/scene_file.h>

#include <covariant/scenes/gltf_loader.h>

namespace covariant {

Scene loadAnyScene(const std::string& path, const LoadLimits& limits) {
  if (isGltfPath(path)) return loadGltfScene(path, limits);
  return loadScene(path, limits);
}

}  // namespace covariant
