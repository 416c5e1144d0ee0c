#pragma once

#include <glm/vec2.hpp>

#include <cstdint>

namespace covariant {

// The stratified sample offsets of pixel (i, j): the centre for spp 1, otherwise one jittered
// point per cell of a ceil(sqrt(spp)) grid, from a generator seeded by (seed, pixel) alone so
// that the image does not depend on the thread count.
glm::dvec2 sampleOffset(std::uint64_t seed, int i, int j, int width, int sample, int spp);

}  // namespace covariant
