#include "common_options.h"

#include <covariant/renderer/limits.h>

namespace covariant {

void addThreadsOption(CLI::App& command, int& threads) {
  command
      .add_option("--threads", threads,
                  "Worker threads, 0.." + std::to_string(kMaxThreads) + " (0 = all cores)")
      ->capture_default_str();
}

void addResolutionOption(CLI::App& command, std::string& resolution) {
  command.add_option(
      "--resolution", resolution,
      "WxH, each side 1.." + std::to_string(kMaxImageSide) + " (default: the camera's resolution)");
}

void addGltfSceneOption(CLI::App& command, int& gltfScene) {
  command
      .add_option("--gltf-scene", gltfScene,
                  "glTF: use the file's scene N instead of its default scene")
      ->check(CLI::NonNegativeNumber);
}

void addSppOption(CLI::App& command, int& spp) {
  command
      .add_option("--spp", spp,
                  "Samples per pixel, 1.." + std::to_string(kMaxSamplesPerPixel) +
                      ", stratified and deterministic (1 = the pixel centre)")
      ->capture_default_str();
}

void addSceneArgument(CLI::App& command, std::string& scene) {
  command.add_option("SCENE", scene, "Scene file (JSON, or glTF .gltf/.glb)")->required();
}

}  // namespace covariant
