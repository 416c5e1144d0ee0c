#pragma once

#include <covariant/scenes/scene.h>
#include <covariant/scenes/scene_loader.h>

#include <iosfwd>
#include <string>

namespace covariant {

struct SceneFileOptions {
  int gltfScene = -1;  // a glTF file's scene to render; -1: the file's default
  std::ostream* warnings =
      nullptr;  // receives "warning: FILE: /pointer: ..." lines (Scene::warnings)
};

// Loads any scene the commands accept, by the file's extension: .gltf and .glb are glTF 2.0
// (loadGltfScene), everything else is a scene file v1 (loadScene), which has no scenes to
// choose from (gltfScene >= 0 is an InputError).
Scene loadAnyScene(const std::string& path, const LoadLimits& limits = {},
                   const SceneFileOptions& options = {});

}  // namespace covariant
