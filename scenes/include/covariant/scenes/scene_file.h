#pragma once

#include <covariant/scenes/scene.h>
#include <covariant/scenes/scene_loader.h>

#include <string>

namespace covariant {

// Loads any scene the commands accept, by the file's extension: .gltf and .glb are glTF 2.0
// (loadGltfScene), everything else is a scene file v1 (loadScene).
Scene loadAnyScene(const std::string& path, const LoadLimits& limits = {});

}  // namespace covariant
