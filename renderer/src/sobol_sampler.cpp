#include <covariant/renderer/sobol_sampler.h>

#include "sample_hash.h"

namespace covariant {

namespace {

// The per-call work is kept to what the values need (bench section `sampler`): each scramble is
// applied in the bit order it works in, so that a point costs three reversals instead of seven,
// and Sobol's second dimension is five shift-xor steps instead of a loop over the index's bits.

// Swaps the bits within each byte; a byte swap then completes the reversal.
std::uint32_t reverseBits(std::uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
  return __builtin_bswap32(x);
}

// The reversal of two words at once: reverseBits(high) in the low half, reverseBits(low) in the
// high half.
std::uint64_t reverseBits(std::uint64_t x) {
  x = ((x >> 1) & 0x5555555555555555ull) | ((x & 0x5555555555555555ull) << 1);
  x = ((x >> 2) & 0x3333333333333333ull) | ((x & 0x3333333333333333ull) << 2);
  x = ((x >> 4) & 0x0F0F0F0F0F0F0F0Full) | ((x & 0x0F0F0F0F0F0F0F0Full) << 4);
  return __builtin_bswap64(x);
}

// Laine and Karras' hash: each bit is flipped depending only on the bits below it, so applied to
// bit-reversed values it flips each digit depending only on the digits above it (Owen scrambling:
// the scramble of x is reverseBits(laineKarrasPermutation(reverseBits(x), seed))).
std::uint32_t laineKarrasPermutation(std::uint32_t x, std::uint32_t seed) {
  x += seed;
  x ^= x * 0x6C50B47Cu;
  x ^= x * 0xB82F1E52u;
  x ^= x * 0xC7AFE638u;
  x ^= x * 0x8D22F6E6u;
  return x;
}

// Sobol's second dimension, bit-reversed. Its direction numbers v_1 = 2^31, v_{k+1} = v_k ^
// (v_k >> 1) are the rows of Pascal's triangle mod 2: bit 31 - j of v_{i+1} is C(i, j) mod 2,
// which by Lucas' theorem is 1 exactly when j's bits are a subset of i's. So bit j of the
// reversed point is the parity of the index's bits i over the supersets i of j: the superset
// transform of the index's bits, one shift-xor per bit of j.
std::uint32_t reversedSobolSecondDimension(std::uint32_t index) {
  index ^= (index >> 1) & 0x55555555u;
  index ^= (index >> 2) & 0x33333333u;
  index ^= (index >> 4) & 0x0F0F0F0Fu;
  index ^= (index >> 8) & 0x00FF00FFu;
  index ^= (index >> 16) & 0x0000FFFFu;
  return index;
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

// The index Owen-scrambled, then each dimension's point (the first dimension: the van der Corput
// sequence, reverseBits(index)) Owen-scrambled by its own seed. The scrambles hash reversed
// words, and the first dimension's point reversed is the shuffled index itself, the second's its
// superset transform; both results are reversed back together.
glm::dvec2 sobolSample2D(std::uint64_t seed, std::uint32_t dimension, std::uint32_t index) {
  const std::uint64_t key = seed ^ (std::uint64_t(dimension) * 0xD1B54A32D192ED03ull);
  const std::uint32_t shuffled =
      reverseBits(laineKarrasPermutation(reverseBits(index), hashToSeed(key)));
  const std::uint32_t x = laineKarrasPermutation(shuffled, hashToSeed(key + 1));
  const std::uint32_t y =
      laineKarrasPermutation(reversedSobolSecondDimension(shuffled), hashToSeed(key + 2));
  const std::uint64_t reversed = reverseBits((std::uint64_t(x) << 32) | y);
  return {unitFromWord(static_cast<std::uint32_t>(reversed)),
          unitFromWord(static_cast<std::uint32_t>(reversed >> 32))};
}

}  // namespace covariant
