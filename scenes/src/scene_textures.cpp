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
  const std::string path = fileRelativeTo(node, folder_);
  const std::filesystem::path key = resolved(path);
  std::shared_ptr<const Texture>& texture = decoded_[key];
  if (texture) return texture;
  try {
    texture = decodeColorTexture(readInputFile(path, maxFileBytes_), kMaxTexturePixels, path);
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
