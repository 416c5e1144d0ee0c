#pragma once

// Where a variant differs from the reference, pixel by pixel: validate's counts of pixels over
// the tolerance, the window that holds most of them, and (validation.h) the instances they show.

#include <covariant/renderer/image.h>
#include <covariant/renderer/validation.h>

#include <cstdint>
#include <vector>

namespace covariant {

// Per pixel 1 where, outside `ties` (empty: none), some RGB channel of the two images differs by
// more than `tolerance`, or by NaN or infinity (one holds a NaN or an infinity the other does not
// hold in that channel); 0 elsewhere.
struct OverTolerance {
  std::vector<std::uint8_t> mask;
  std::uint64_t pixels = 0;     // the 1s
  std::uint64_t nonFinite = 0;  // of them, the pixels with a NaN or infinite difference
};
OverTolerance overTolerance(const Image& reference, const Image& variant, double tolerance,
                            const std::vector<std::uint8_t>& ties);

// The kWorstRegionSide square (clipped to the image) with the most 1s of `mask`, searched on a
// grid of half its side; empty when the mask has none.
PixelRegion worstRegionOf(const std::vector<std::uint8_t>& mask, int width, int height);

}  // namespace covariant
