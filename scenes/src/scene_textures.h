#pragma once

// The textures a scene file's materials name ("albedo_texture", "normal_texture"): each image
// file decoded once per encoding, however many materials use it, and charged to the load's memory
// budget.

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

  // The image named by the string `node` (a PNG or JPEG). InputError at the node for a missing,
  // broken or oversized image, ResourceError there when the budget is exceeded.
  DecodedImage image(const JsonNode& node, TexelEncoding encoding);

 private:
  std::filesystem::path folder_;
  std::uint64_t maxFileBytes_;
  LoadBudget& budget_;
  // By resolved path and encoding: one image may serve as colour and as data.
  std::map<std::pair<std::filesystem::path, TexelEncoding>, DecodedImage> decoded_;
};

}  // namespace covariant
