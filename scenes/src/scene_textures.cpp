#include "scene_textures.h"

#include <covariant/util/input_error.h>
#include <covariant/util/input_file.h>

#include <system_error>

namespace covariant {

namespace {

// One key for the spellings of one file ("a.png", "./a.png", "x/../a.png").
std::filesystem::path resolved(const std::filesystem::path& path) {
  std::error_code error;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, error);
  return error ? path.lexically_normal() : canonical;
}

}  // namespace

DecodedImage SceneTextures::image(const JsonNode& node, TexelEncoding encoding) {
  const std::string path = fileRelativeTo(node, folder_);
  const auto key = std::make_pair(resolved(path), encoding);
  DecodedImage& image = decoded_[key];
  if (image.color) return image;
  try {
    image = decodeImage(readInputFile(path, maxFileBytes_), kMaxTexturePixels, path, encoding);
  } catch (const InputError& e) {
    decoded_.erase(key);
    node.fail(e.what());
  } catch (const ResourceError& e) {
    decoded_.erase(key);
    throw ResourceError(node.location() + ": " + e.what());
  }
  budget_.commit(image.memoryBytes(), node.pointer(), "decoding the texture " + path);
  return image;
}

}  // namespace covariant
