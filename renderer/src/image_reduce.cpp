#include <covariant/renderer/image_reduce.h>

#include <algorithm>
#include <limits>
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
// means below a few.
Image boxReduced(const Image& image, int factor) {
  if (factor == 1) return image;
  Image out = reducedShape(image, factor);
  std::vector<float> count(static_cast<std::size_t>(out.width) * out.height, 0.f);
  const std::size_t channels = image.channelCount();
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      float* o = out.at(x / factor, y / factor);
      const float* i = image.at(x, y);
      for (std::size_t c = 0; c < channels; ++c) o[c] += i[c];
      count[static_cast<std::size_t>(y / factor) * out.width + x / factor] += 1.f;
    }
  for (std::size_t p = 0; p < count.size(); ++p)
    for (std::size_t c = 0; c < channels; ++c) out.pixels[p * channels + c] /= count[p];
  return out;
}

Image maxReduced(const Image& image, int factor) {
  Image out = reducedShape(image, factor);
  const std::size_t channels = image.channelCount();
  std::fill(out.pixels.begin(), out.pixels.end(), -std::numeric_limits<float>::infinity());
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      float* o = out.at(x / factor, y / factor);
      const float* i = image.at(x, y);
      for (std::size_t c = 0; c < channels; ++c) o[c] = std::max(o[c], i[c]);
    }
  return out;
}

}  // namespace covariant
