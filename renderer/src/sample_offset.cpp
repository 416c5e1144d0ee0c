#include <covariant/renderer/sample_offset.h>

#include <cmath>

namespace covariant {

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double unitFromBits(std::uint64_t bits) {
  return double(bits >> 11) * 0x1.0p-53;
}

}  // namespace

glm::dvec2 sampleOffset(std::uint64_t seed, int i, int j, int width, int sample, int spp) {
  if (spp == 1) return {0.5, 0.5};
  const int nx = static_cast<int>(std::ceil(std::sqrt(double(spp))));
  const int ny = (spp + nx - 1) / nx;
  const std::uint64_t pixel = static_cast<std::uint64_t>(j) * static_cast<std::uint64_t>(width) + i;
  const std::uint64_t key = splitmix64(
      splitmix64(seed) ^ (pixel * 0x100000001B3ull + static_cast<std::uint64_t>(sample)));
  const double jx = unitFromBits(splitmix64(key));
  const double jy = unitFromBits(splitmix64(key ^ 0xD1B54A32D192ED03ull));
  return {((sample % nx) + jx) / nx, ((sample / nx) % ny + jy) / ny};
}

}  // namespace covariant
