#pragma once

// Decoding a colour texture's PNG or JPEG bytes (OpenImageIO, from memory) to linear RGB.

#include <covariant/scenes/texture.h>

#include <cstdint>
#include <memory>
#include <string>

namespace covariant {

// How a texture's texels are encoded: sRGB (glTF's base colour and emissive textures) or linear
// data (metallic-roughness, occlusion), which is kept as decoded.
enum class TexelEncoding { kSrgb, kLinear };

// The image in `bytes` as linear RGB: the sRGB transfer function undone for kSrgb, grey
// replicated, alpha dropped. The header is read
// first: more than `maxPixels` texels (a decompression bomb, or merely too large) is refused
// before any pixel is decoded. Throws InputError at `location` for what is not a PNG or JPEG,
// a broken or truncated image, and one beyond the limit.
std::shared_ptr<const Texture> decodeColorTexture(const std::string& bytes, std::uint64_t maxPixels,
                                                  const std::string& location,
                                                  TexelEncoding encoding = TexelEncoding::kSrgb);

}  // namespace covariant
