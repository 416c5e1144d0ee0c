#pragma once

// The textures a scene file's materials name ("albedo_texture"): each image file decoded once,
// however many materials use it, and charged to the load's memory budget.

#include <covariant/scenes/texture.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <utility>

#include "json_node.h"
#include "load_estimates.h"
#include "texture_image.h"

namespace covariant {

class SceneTextures {
 public:
  // Paths are relative to `folder`; a file may have `maxFileBytes`; `budget` is charged.
  SceneTextures(std::filesystem::path folder, std::uint64_t maxFileBytes, LoadBudget& budget)
      : folder_(std::move(folder)), maxFileBytes_(maxFileBytes), budget_(budget) {}

  // The texture named by the string `node` (a PNG or JPEG, sRGB). InputError at the node for a
  // missing, broken or oversized image, ResourceError there when the budget is exceeded.
  std::shared_ptr<const Texture> albedo(const JsonNode& node);
  // The same for a texture of linear data (metallic-roughness, occlusion): not sRGB-decoded.
  std::shared_ptr<const Texture> linearData(const JsonNode& node);

 private:
  std::shared_ptr<const Texture> decode(const JsonNode& node, TexelEncoding encoding);

  std::filesystem::path folder_;
  std::uint64_t maxFileBytes_;
  LoadBudget& budget_;
  // By resolved path and encoding: one image may serve as colour and as data.
  std::map<std::pair<std::filesystem::path, TexelEncoding>, std::shared_ptr<const Texture>>
      decoded_;
};

}  // namespace covariant
