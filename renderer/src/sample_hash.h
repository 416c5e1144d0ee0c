#pragma once

// The hashes every random decision of a render is drawn from, so that a pixel's samples are the
// same whatever the thread count, tile order or rank: a sample's key from (seed, pixel, sample),
// each ray's from the sample's key and its depth, and a unit number per (ray, surface).

#include <cstdint>

namespace covariant {

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// [0, 1) from the top 53 bits.
inline double unitFromBits(std::uint64_t bits) {
  return double(bits >> 11) * 0x1.0p-53;
}

// Sample `sample` of pixel `pixel` (row-major index j W + i).
inline std::uint64_t sampleKey(std::uint64_t seed, std::uint64_t pixel, int sample) {
  return splitmix64(splitmix64(seed) ^
                    (pixel * 0x100000001B3ull + static_cast<std::uint64_t>(sample)));
}

// Ray `depth` of a sample: 0 the camera ray, 1 + k the shadow ray towards light k.
inline std::uint64_t rayKey(std::uint64_t sample, std::uint64_t depth) {
  return splitmix64(sample ^ (0xD6E8FEB86659FD93ull * (depth + 1)));
}

// The unit number a ray draws for one surface (instance, triangle): the same whichever order
// traversal meets the surfaces in, and independent between surfaces and between rays.
inline double surfaceUnit(std::uint64_t ray, std::uint32_t instance, std::uint32_t primitive) {
  return unitFromBits(
      splitmix64(ray ^ splitmix64((std::uint64_t(instance) << 32) | std::uint64_t(primitive))));
}

}  // namespace covariant
