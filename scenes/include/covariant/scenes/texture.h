#pragma once

// Colour textures as materials use them: decoded once to linear RGB and handed to OpenImageIO's
// TextureSystem, which looks them up at each hit with a glTF sampler's wrap, filter and
// mipmap modes after the KHR_texture_transform matrix.

#include <cstdint>
#include <glm/glm.hpp>
#include <memory>
#include <vector>

namespace covariant {

// The most texels one texture may have (4096 x 4096): a larger image, or a decompression bomb
// claiming to be one, is refused from its header.
inline constexpr std::uint64_t kMaxTexturePixels = std::uint64_t{1} << 24;

// Linear RGB texels, row by row from the top: texel (0, 0) covers uv (0, 0) as in glTF. The
// texels are served from memory to the process's TextureSystem under a name of their own (its
// image cache reads them, and builds the MIP levels, on first use) until the texture is
// destroyed.
class Texture {
 public:
  // Throws ResourceError when the TextureSystem cannot take the image.
  Texture(int width, int height, std::vector<glm::vec3> texels);
  ~Texture();
  Texture(const Texture&) = delete;
  Texture& operator=(const Texture&) = delete;

  const int width;
  const int height;
  const std::vector<glm::vec3> texels;

  const glm::vec3& at(int x, int y) const {
    return texels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(x)];
  }

  // What the texels and the image cache's copy of them, MIP levels included, take at most.
  std::uint64_t memoryBytes() const;

  struct Registration;  // the TextureSystem's name and handle (texture.cpp)
  const Registration& registration() const { return *registration_; }

 private:
  std::unique_ptr<Registration> registration_;
};

enum class TextureWrap { kRepeat, kClampToEdge, kMirroredRepeat };

// glTF minFilter's use of MIP levels: none (NEAREST, LINEAR), the nearest level
// (*_MIPMAP_NEAREST), or a blend of the two nearest (*_MIPMAP_LINEAR, and no minFilter).
enum class MipFilter { kNone, kNearestLevel, kBetweenLevels };

// One material's use of a texture; without `texture` the slot is unused and looks up 1.
struct TextureSlot {
  std::shared_ptr<const Texture> texture;  // shared: a texture is often used by many materials
  int texCoord = 0;                        // which texture coordinate set, 0 or 1
  TextureWrap wrapS = TextureWrap::kRepeat;
  TextureWrap wrapT = TextureWrap::kRepeat;
  bool nearest = false;     // magFilter NEAREST; otherwise bilinear
  bool minNearest = false;  // minFilter NEAREST*: the closest texel of a MIP level; else bilinear
  MipFilter mip = MipFilter::kBetweenLevels;
  glm::mat3 uvFromMesh{1.f};  // KHR_texture_transform: uv = M (u, v, 1)
};

// The footprint of a lookup: how mesh texture coordinates change from one pixel to the next
// (x) and to the one below (y). Zero is a point: the full-resolution image, magnified. The
// renderer gives each primary ray its pixel's.
struct UvFootprint {
  glm::vec2 dx{0.f};
  glm::vec2 dy{0.f};
};

// The slot's colour at mesh texture coordinates `uv`: transformed, then looked up by the
// TextureSystem with the slot's wrap modes per axis, its filter (magFilter where the footprint
// covers less than a texel, minFilter where it covers more) and its MIP mode. White for an
// unused slot.
glm::vec3 sampleTexture(const TextureSlot& slot, glm::vec2 uv, const UvFootprint& footprint = {});

}  // namespace covariant
