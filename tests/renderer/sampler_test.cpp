#include <covariant/renderer/sample_offset.h>
#include <covariant/renderer/sobol_sampler.h>
#include <gtest/gtest.h>

#include <bitset>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "sample_hash.h"

namespace covariant {
namespace {

constexpr int kWidth = 16, kPixels = 16 * 16;

// The fraction of pixel (i, j)'s samples below a horizontal edge at `edge` of the pixel's
// height (or left of a vertical one): the pixel's estimate of the edge's coverage.
double coverage(int pixel, int spp, double edge, bool vertical) {
  int below = 0;
  for (int s = 0; s < spp; ++s) {
    const glm::dvec2 o = sampleOffset(7, pixel % kWidth, pixel / kWidth, kWidth, s, spp);
    below += (vertical ? o.x : o.y) < edge;
  }
  return double(below) / spp;
}

// The edge: crossing a pixel row at 45.8% of its height. The old ceil(sqrt N)^2 grid
// was off by -0.157 at 3 samples, -0.093 at 5, -0.057 at 8 and 32. Every N from 2 to 256 (1 is
// the pixel centre by definition): each pixel is within popcount(N)/N of the truth (the first N
// points are one net per bit of N, each off by less than one point), and the mean over 256
// pixels, each with its own scramble, is unbiased within 5 standard errors.
TEST(SobolSampler, EdgeCoverageIsStratifiedAndUnbiasedForEveryCount) {
  const double edge = 0.458;
  for (bool vertical : {false, true}) {
    for (int spp = 2; spp <= 256; ++spp) {
      const double bound = double(std::bitset<32>(spp).count()) / spp + 1e-12;
      double sum = 0.0, sumSquares = 0.0;
      for (int pixel = 0; pixel < kPixels; ++pixel) {
        const double error = coverage(pixel, spp, edge, vertical) - edge;
        ASSERT_LE(std::abs(error), bound) << "spp " << spp << " pixel " << pixel;
        sum += error;
        sumSquares += error * error;
      }
      const double mean = sum / kPixels;
      const double variance = std::max(sumSquares / kPixels - mean * mean, 1e-8);
      EXPECT_LE(std::abs(mean), 5.0 * std::sqrt(variance / kPixels) + 1e-6)
          << "spp " << spp << (vertical ? " vertical" : " horizontal");
    }
  }
}

TEST(SobolSampler, OnePixelCentreSample) {
  EXPECT_EQ(sampleOffset(7, 3, 4, 10, 0, 1), glm::dvec2(0.5, 0.5));
}

// A power-of-two count of samples is a (0, m, 2)-net: every elementary box of area 1/N (2^a by
// 2^b cells with a + b = m) holds exactly one point.
TEST(SobolSampler, PowerOfTwoCountsAreNets) {
  for (int m = 1; m <= 8; ++m) {
    const int n = 1 << m;
    for (int pixel : {0, 17, 255}) {
      std::vector<glm::dvec2> points;
      for (int s = 0; s < n; ++s)
        points.push_back(sampleOffset(3, pixel % kWidth, pixel / kWidth, kWidth, s, n));
      for (int a = 0; a <= m; ++a) {
        std::set<std::pair<int, int>> cells;
        for (const glm::dvec2& p : points)
          cells.insert({int(p.x * (1 << a)), int(p.y * (1 << (m - a)))});
        EXPECT_EQ(cells.size(), std::size_t(n)) << "N " << n << " boxes 2^" << a;
      }
    }
  }
}

TEST(SobolSampler, DeterministicAndDecorrelated) {
  EXPECT_EQ(sampleOffset(7, 3, 4, 10, 2, 4), sampleOffset(7, 3, 4, 10, 2, 4));
  EXPECT_NE(sampleOffset(7, 3, 4, 10, 2, 4), sampleOffset(8, 3, 4, 10, 2, 4));
  EXPECT_NE(sampleOffset(7, 3, 4, 10, 2, 4), sampleOffset(7, 4, 4, 10, 2, 4));
  const std::uint64_t pixel = pixelSequence(7, 12);
  EXPECT_NE(sobolSample2D(pixel, 0, 5), sobolSample2D(pixel, 1, 5));
  for (std::uint32_t d = 0; d < 4; ++d)
    for (std::uint32_t s = 0; s < 64; ++s) {
      const glm::dvec2 p = sobolSample2D(pixel, d, s);
      ASSERT_TRUE(p.x >= 0.0 && p.x < 1.0 && p.y >= 0.0 && p.y < 1.0);
    }
}

// Burley's construction as written in the paper, one step per definition: bit reversal bit by
// bit, Owen scrambling as reversed Laine-Karras hashing, Sobol's second dimension from its
// direction numbers. The sampler computes the same values with fewer operations.
std::uint32_t reversedBitByBit(std::uint32_t x) {
  std::uint32_t r = 0;
  for (int b = 0; b < 32; ++b) r |= ((x >> b) & 1u) << (31 - b);
  return r;
}

std::uint32_t owenScrambled(std::uint32_t x, std::uint32_t seed) {
  x = reversedBitByBit(x) + seed;
  for (std::uint32_t m : {0x6C50B47Cu, 0xB82F1E52u, 0xC7AFE638u, 0x8D22F6E6u}) x ^= x * m;
  return reversedBitByBit(x);
}

std::uint32_t sobolSecondDimension(std::uint32_t index) {
  std::uint32_t result = 0, v = 1u << 31;
  for (int bit = 0; bit < 32; ++bit, v ^= v >> 1)
    if ((index >> bit) & 1u) result ^= v;
  return result;
}

glm::dvec2 burleySample(std::uint64_t seed, std::uint32_t dimension, std::uint32_t index) {
  const std::uint64_t key = seed ^ (std::uint64_t(dimension) * 0xD1B54A32D192ED03ull);
  const auto scrambleSeed = [key](std::uint64_t k) {
    const std::uint64_t h = splitmix64(key + k);
    return static_cast<std::uint32_t>(h ^ (h >> 32));
  };
  const std::uint32_t shuffled = owenScrambled(index, scrambleSeed(0));
  return {owenScrambled(reversedBitByBit(shuffled), scrambleSeed(1)) * 0x1.0p-32,
          owenScrambled(sobolSecondDimension(shuffled), scrambleSeed(2)) * 0x1.0p-32};
}

// Every value exactly as the definition gives it: random sequences, dimensions and indices up to
// 2^32 - 1, and every index below 4096 of one pixel.
TEST(SobolSampler, EqualsBurleysConstructionBitForBit) {
  std::mt19937_64 rng(21);
  for (int k = 0; k < 100000; ++k) {
    const std::uint64_t seed = rng();
    const auto dimension = static_cast<std::uint32_t>(rng() % 64);
    const auto index = static_cast<std::uint32_t>(rng());
    ASSERT_EQ(sobolSample2D(seed, dimension, index), burleySample(seed, dimension, index))
        << "seed " << seed << " dimension " << dimension << " index " << index;
  }
  const std::uint64_t pixel = pixelSequence(7, 12);
  for (std::uint32_t index = 0; index < 4096; ++index)
    ASSERT_EQ(sobolSample2D(pixel, kPixelOffsetDimension, index),
              burleySample(pixel, kPixelOffsetDimension, index))
        << "index " << index;
}

}  // namespace
}  // namespace covariant
