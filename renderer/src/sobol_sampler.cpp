#include <covariant/renderer/sobol_sampler.h>

#include "sample_hash.h"

namespace covariant {

namespace {

std::uint32_t reverseBits(std::uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
  x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
  return (x >> 16) | (x << 16);
}

// Laine and Karras' hash: each bit is flipped depending only on the bits below it, so applied to
// bit-reversed values it flips each digit depending only on the digits above it (Owen scrambling).
std::uint32_t laineKarrasPermutation(std::uint32_t x, std::uint32_t seed) {
  x += seed;
  x ^= x * 0x6C50B47Cu;
  x ^= x * 0xB82F1E52u;
  x ^= x * 0xC7AFE638u;
  x ^= x * 0x8D22F6E6u;
  return x;
}

std::uint32_t nestedUniformScramble(std::uint32_t x, std::uint32_t seed) {
  return reverseBits(laineKarrasPermutation(reverseBits(x), seed));
}

// Sobol's second dimension: direction numbers v_1 = 2^31, v_{k+1} = v_k ^ (v_k >> 1). The first
// is the van der Corput sequence, reverseBits(index).
std::uint32_t sobolSecondDimension(std::uint32_t index) {
  std::uint32_t result = 0;
  for (std::uint32_t v = 1u << 31; index != 0; index >>= 1, v ^= v >> 1)
    if (index & 1u) result ^= v;
  return result;
}

std::uint32_t hashToSeed(std::uint64_t x) {
  x = splitmix64(x);
  return static_cast<std::uint32_t>(x ^ (x >> 32));
}

// [0, 1) from all 32 bits of a scrambled Sobol coordinate.
double unitFromWord(std::uint32_t bits) {
  return bits * 0x1.0p-32;
}

}  // namespace

std::uint64_t pixelSequence(std::uint64_t seed, std::uint64_t pixel) {
  return splitmix64(splitmix64(seed) ^ pixel);
}

glm::dvec2 sobolSample2D(std::uint64_t seed, std::uint32_t dimension, std::uint32_t index) {
  const std::uint64_t key = seed ^ (std::uint64_t(dimension) * 0xD1B54A32D192ED03ull);
  const std::uint32_t shuffled = nestedUniformScramble(index, hashToSeed(key));
  const std::uint32_t x = nestedUniformScramble(reverseBits(shuffled), hashToSeed(key + 1));
  const std::uint32_t y =
      nestedUniformScramble(sobolSecondDimension(shuffled), hashToSeed(key + 2));
  return {unitFromWord(x), unitFromWord(y)};
}

}  // namespace covariant
