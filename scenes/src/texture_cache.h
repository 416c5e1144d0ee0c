#pragma once

// The process's OpenImageIO TextureSystem, and the in-memory ImageInput through which its image
// cache reads the texels of a Texture (never a file: the images were decoded, checked and
// sRGB-decoded by the loader, texture_image.h).

#include <covariant/scenes/texture.h>

#include <OpenImageIO/texture.h>

namespace covariant {

// Created on first use with automatic MIP levels (the cache builds them from the texels) and
// 64x64 tiles, so that large textures are cached in pieces; never destroyed.
OIIO::TextureSystem& textureSystem();

// Declares `texture`'s texels to the image cache as the image `name`; the cache reads them from
// `texture` whenever it needs them, so `texture` must outlive the entry (invalidate it first).
// False, with the cache's error pending, if the cache refused it.
bool addToImageCache(OIIO::ustring name, const Texture& texture);

}  // namespace covariant
