#include <covariant/scenes/image_size.h>

namespace covariant {

std::string imageSizeProblem(long long width, long long height) {
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (width < 1 || height < 1 || width > kMaxImageSide || height > kMaxImageSide)
    return "each side must be between 1 and " + std::to_string(kMaxImageSide) + ", got " + size;
  if (width * height > kMaxImagePixels)
    return size + " is " + std::to_string(width * height) + " pixels, more than 2^26 (" +
           std::to_string(kMaxImagePixels) + ")";
  return {};
}

}  // namespace covariant
