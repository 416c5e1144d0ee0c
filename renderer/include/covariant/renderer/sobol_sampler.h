#pragma once

// Owen-scrambled Sobol points (Burley, "Practical Hash-based Owen Scrambling", JCGT 2020): the
// first two Sobol dimensions, each Owen-scrambled by a hash, with the sample index shuffled by
// the same kind of scramble so that every dimension pair of a path gets its own decorrelated
// copy of the sequence. Any power-of-two run of indices forms a (0, m, 2)-net, so the first N
// points are stratified for every N (as unions of such nets, one per bit set in N), and every
// point is uniform on [0, 1)^2, so the estimate is unbiased for every N.

#include <cstdint>
#include <glm/glm.hpp>

namespace covariant {

// The dimension pairs of a camera sample, one per decision it draws.
enum SampleDimension : std::uint32_t {
  kPixelOffsetDimension = 0,  // where in the pixel the camera ray goes
  kEnvironmentDimension = 1,  // the environment light's direction
  // Direct lighting from sampled lights (light_sampler.h):
  kEmitterPointDimension = 2,   // the point on an emitter's triangle
  kBrdfDirectionDimension = 3,  // the direction within the chosen lobe
  kLightChoiceDimension = 4,    // x: which light (emitter triangle), y: which lobe
  // A path's continuation from a vertex (path_tracer.h):
  kBounceDirectionDimension = 5,  // the direction within the chosen lobe
  kBounceLobeDimension = 6,       // x: which lobe, y: Russian roulette
};

// Every vertex of a path draws from its own copy of the pairs after the pixel offset: those of
// the vertex at depth d lie d kDimensionsPerDepth further on (the camera's hit, depth 0, as is).
constexpr std::uint32_t kDimensionsPerDepth = 6;

constexpr std::uint32_t atDepth(std::uint32_t dimension, int depth) {
  return dimension + kDimensionsPerDepth * static_cast<std::uint32_t>(depth);
}

// The sequence of one pixel: a hash of the render's seed and the pixel's index, so that the
// image does not depend on the thread count or tile order.
std::uint64_t pixelSequence(std::uint64_t seed, std::uint64_t pixel);

// Point `index` of pixel sequence `seed` in dimension pair `dimension` (0: the pixel offset).
glm::dvec2 sobolSample2D(std::uint64_t seed, std::uint32_t dimension, std::uint32_t index);

}  // namespace covariant
