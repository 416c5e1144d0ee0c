#pragma once

// Colour textures as materials use them: decoded once to linear RGB, looked up at each hit
// with a glTF sampler's wrap and filter modes after the KHR_texture_transform matrix.

#include <cstdint>
#include <glm/glm.hpp>
#include <memory>
#include <vector>

namespace covariant {

// The most texels one texture may have (4096 x 4096): a larger image, or a decompression bomb
// claiming to be one, is refused from its header.
inline constexpr std::uint64_t kMaxTexturePixels = std::uint64_t{1} << 24;

// Linear RGB texels, row by row from the top: texel (0, 0) covers uv (0, 0) as in glTF.
struct Texture {
  int width = 0;
  int height = 0;
  std::vector<glm::vec3> texels;

  const glm::vec3& at(int x, int y) const {
    return texels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(x)];
  }
};

enum class TextureWrap { kRepeat, kClampToEdge, kMirroredRepeat };

// One material's use of a texture; without `texture` the slot is unused and looks up 1.
struct TextureSlot {
  std::shared_ptr<const Texture> texture;  // shared: a texture is often used by many materials
  int texCoord = 0;                        // which texture coordinate set, 0 or 1
  TextureWrap wrapS = TextureWrap::kRepeat;
  TextureWrap wrapT = TextureWrap::kRepeat;
  bool nearest = false;       // magFilter NEAREST; otherwise bilinear
  glm::mat3 uvFromMesh{1.f};  // KHR_texture_transform: uv = M (u, v, 1)
};

// The slot's colour at mesh texture coordinates `uv`: transformed, wrapped per axis, then the
// nearest texel or a bilinear blend of four (on the full-resolution image: rays carry no
// footprint to pick a mip level by). White for an unused slot.
glm::vec3 sampleTexture(const TextureSlot& slot, glm::vec2 uv);

}  // namespace covariant
