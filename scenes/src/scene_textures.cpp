#include "scene_textures.h"

#include <covariant/util/input_error.h>
#include <covariant/util/input_file.h>

#include <system_error>

#include "texture_image.h"

namespace covariant {

namespace {

// One key for the spellings of one file ("a.png", "./a.png", "x/../a.png").
std::filesystem::path resolved(const std::filesystem::path& path) {
  std::error_code error;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, error);
  return error ? path.lexically_normal() : canonical;
}

}  // namespace

std::shared_ptr<const Texture> SceneTextures::albedo(const JsonNode& node) {
  return decode(node, TexelEncoding::kSrgb);
}

std::shared_ptr<const Texture> SceneTextures::linearData(const JsonNode& node) {
  return decode(node, TexelEncoding::kLinear);
}

std::shared_ptr<const Texture> SceneTextures::decode(const JsonNode& node, TexelEncoding encoding) {
  const std::string path = fileRelativeTo(node, folder_);
  const auto key = std::make_pair(resolved(path), encoding);
  std::shared_ptr<const Texture>& texture = decoded_[key];
  if (texture) return texture;
  try {
    texture =
        decodeColorTexture(readInputFile(path, maxFileBytes_), kMaxTexturePixels, path, encoding);
  } catch (const InputError& e) {
    decoded_.erase(key);
    node.fail(e.what());
  } catch (const ResourceError& e) {
    throw ResourceError(node.location() + ": " + e.what());
  }
  budget_.commit(texture->memoryBytes(), node.pointer(), "decoding the texture " + path);
  return texture;
}

}  // namespace covariant
