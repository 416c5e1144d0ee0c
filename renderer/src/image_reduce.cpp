#include <covariant/renderer/image_reduce.h>

#include <OpenImageIO/imagebufalgo.h>
#include <algorithm>
#include <stdexcept>

#include "image_buf.h"

namespace covariant {

namespace {

Image reducedShape(const Image& image, int factor) {
  if (factor < 1) throw std::invalid_argument("image reduction by a factor below 1");
  return Image((image.width + factor - 1) / factor, (image.height + factor - 1) / factor,
               image.channels);
}

}  // namespace

// By hand: OIIO's resize with its box filter took 50 ms for a 1024 x 1024 RGBA image, the block
// means below a few. Blocks are walked row by row, without a division per pixel.
Image boxReduced(const Image& image, int factor) {
  if (factor == 1) return image;
  Image out = reducedShape(image, factor);
  const std::size_t channels = image.channelCount();
  for (int y = 0; y < image.height; ++y) {
    const float* in = image.at(0, y);
    float* sum = out.at(0, y / factor);
    for (int x0 = 0; x0 < image.width; x0 += factor, sum += channels)
      for (int x = x0; x < std::min(x0 + factor, image.width); ++x, in += channels)
        for (std::size_t c = 0; c < channels; ++c) sum[c] += in[c];
  }
  for (int by = 0; by < out.height; ++by)
    for (int bx = 0; bx < out.width; ++bx) {
      const int count = (std::min(factor, image.width - bx * factor) *
                         std::min(factor, image.height - by * factor));
      float* mean = out.at(bx, by);
      for (std::size_t c = 0; c < channels; ++c) mean[c] /= float(count);
    }
  return out;
}

Image zoomedRegion(const Image& image, int x, int y, int width, int height, int zoom) {
  if (zoom < 1 || width < 1 || height < 1 || x < 0 || y < 0 || x + width > image.width ||
      y + height > image.height)
    throw std::invalid_argument("zoomed region outside the image");
  // cut moves the region's origin to (0, 0); resample without interpolation takes the nearest
  // pixel, so each one becomes a zoom x zoom block.
  const OIIO::ImageBuf region =
      OIIO::ImageBufAlgo::cut(wrapImage(image), OIIO::ROI(x, x + width, y, y + height));
  Image out(width * zoom, height * zoom, image.channels);
  OIIO::ImageBuf zoomed(OIIO::ImageSpec(out.width, out.height, static_cast<int>(out.channelCount()),
                                        OIIO::TypeDesc::FLOAT),
                        out.pixels.data());
  if (!OIIO::ImageBufAlgo::resample(zoomed, region, false))
    throw std::runtime_error("zooming a region failed: " + zoomed.geterror());
  return out;
}

}  // namespace covariant
