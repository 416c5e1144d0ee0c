#pragma once

#include <covariant/renderer/image.h>

#include <OpenImageIO/imagebuf.h>

namespace covariant {

// An ImageBuf over the Image's own pixels (no copy), read-only by convention: OIIO takes a
// non-const pointer for wrapped buffers even when it only reads them.
inline OIIO::ImageBuf wrapImage(const Image& image) {
  const OIIO::ImageSpec spec(image.width, image.height, static_cast<int>(image.channelCount()),
                             OIIO::TypeDesc::FLOAT);
  return OIIO::ImageBuf(spec, const_cast<float*>(image.pixels.data()));
}

}  // namespace covariant
