#pragma once

#include <covariant/renderer/image.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace covariant {

// Decades of the heat map's logarithmic scale below and above the tolerance.
inline constexpr double kHeatMapDecadesBelow = 3.0;
inline constexpr double kHeatMapDecadesAbove = 3.0;

// Writes a false-colour PNG of |variant - reference| (RGB): per pixel the largest channel
// difference d, on a log scale from tolerance * 10^-3 (the dark end of OIIO's "inferno" colour
// map; exact agreement and anything below is black) to tolerance * 10^3 (its bright end), so
// that the tolerance sits in the middle (red): float noise shows as dark purple, failures as
// orange to yellow. Written through a temporary file and a rename like every other output.
void writeDifferenceHeatMap(const Image& reference, const Image& variant, double tolerance,
                            const std::string& path);

// The largest channel difference of R, G, B at pixel `p` (in double, as the comparison takes
// them); infinite where one is NaN, so that it wins every maximum.
inline float largestDifference(const Image& a, const Image& b, std::size_t p) {
  double d = 0.0;
  for (std::size_t c = 0; c < 3; ++c) {
    const double e = std::abs(double(a.pixels[p * a.channelCount() + c]) -
                              double(b.pixels[p * b.channelCount() + c]));
    if (std::isnan(e)) return std::numeric_limits<float>::infinity();
    d = std::max(d, e);
  }
  return static_cast<float>(d);
}

// Per pixel, one channel: largestDifference.
Image largestDifferences(const Image& reference, const Image& variant);

// Per pixel t in [0, 1], one channel: where a difference (largestDifferences) sits on that log
// scale (0: below it or exact, so that a caller can draw something else there; 1: at or above
// its top). heatMapColours gives the map's colours of these positions.
Image scalePositions(const Image& differences, double tolerance);

// scalePositions of the largestDifferences of two images.
Image differenceScalePositions(const Image& reference, const Image& variant, double tolerance);

// The colour map of scale positions t (one channel): display R, G, B.
Image heatMapColours(const Image& positions);

// The scale itself, left (tolerance * 10^-3) to right (tolerance * 10^3): display R, G, B.
Image heatMapColourBar(int width, int height);

}  // namespace covariant
