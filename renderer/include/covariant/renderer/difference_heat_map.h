#pragma once

#include <covariant/renderer/image.h>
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

// Per pixel t in [0, 1], one channel: where the largest channel difference sits on that log scale
// (0: below it or exact, so that a caller can draw something else there; 1: at or above its top,
// or NaN). heatMapColours gives the map's colours of these positions.
Image differenceScalePositions(const Image& reference, const Image& variant, double tolerance);

// The colour map of scale positions t (one channel): display R, G, B.
Image heatMapColours(const Image& positions);

// The scale itself, left (tolerance * 10^-3) to right (tolerance * 10^3): display R, G, B.
Image heatMapColourBar(int width, int height);

}  // namespace covariant
