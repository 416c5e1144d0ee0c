#include <covariant/renderer/image_reduce.h>

#include <algorithm>
#include <stdexcept>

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

}  // namespace covariant
