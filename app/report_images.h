#pragma once

// The pictures of validate's HTML report, each a PNG data URI: the variants' images, their heat
// maps over a dimmed copy of the reference, and the heat map's colour bar.

#include <covariant/renderer/validation.h>

#include <string>
#include <vector>

namespace covariant {

// The colour of a geometric-tie pixel in the heat maps (not in the inferno map), and how bright
// the reference shows under them.
inline constexpr unsigned char kTieColour[3] = {0, 230, 255};
inline constexpr float kDimmedReference = 0.3f;

struct ReportImages {
  int width = 0, height = 0;          // of every image but the colour bar
  std::string reference;              // the reference's image
  std::vector<std::string> variants;  // report.variants order: each variant's image
  std::vector<std::string> heatMaps;  // report.variants order: its heat map over the reference
  std::string colourBar;
  int colourBarWidth = 0, colourBarHeight = 0;
};

// Encodes every picture of the report, in parallel.
ReportImages encodeReportImages(const ValidationReport& report);

// The heat map of `variant` against `reference` (difference_heat_map.h) drawn over the reference
// at kDimmedReference brightness: exact agreement and differences below the scale show the
// reference, ties (1 in `ties`; empty: none) show kTieColour. Display values, R G B.
Image heatMapOverReference(const Image& reference, const Image& variant, double tolerance,
                           const std::vector<std::uint8_t>& ties);

}  // namespace covariant
