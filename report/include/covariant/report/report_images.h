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

// The worst region of a failing variant (VariantComparison::worstRegion), zoomed: the reference,
// the variant and the heat map of their difference, each zoom x zoom display pixels per pixel.
struct RegionCrop {
  PixelRegion region;  // in image pixels; empty: no crop (the variant does not fail)
  int zoom = 1;
  int width = 0, height = 0;  // of each picture
  std::string reference, variant, heatMap;
};

struct ReportImages {
  int width = 0, height = 0;          // of every image but the colour bar (page size)
  std::string reference;              // the reference's image
  std::vector<std::string> variants;  // report.variants order: each variant's image
  std::vector<std::string> heatMaps;  // report.variants order: its heat map over the reference
  std::vector<RegionCrop> crops;      // report.variants order: for failing variants
  std::string colourBar;
  int colourBarWidth = 0, colourBarHeight = 0;
};

// Crops are shown about this many display pixels on a side.
inline constexpr int kCropDisplaySide = 256;

// Encodes every picture of the report, in parallel. The page shows pictures at most 720 pixels on
// a side: larger renders are reduced by a whole factor, colour images by averaging (OIIO's box
// filter) and heat maps by the largest difference in each block, so that a single differing pixel
// still shows. Full-size images are what --out-dir writes. Each failing variant's worst region
// is cut from the full-size images and zoomed by nearest neighbour (RegionCrop).
ReportImages encodeReportImages(const ValidationReport& report);

// The reference's display values (displayImage) at the page's size, at kDimmedReference
// brightness: one grey channel.
Image dimmedBackdrop(const Image& display);

// The heat map of `variant` against `reference` (difference_heat_map.h), reduced by `factor`
// (the largest difference of each block), over `backdrop` (dimmedBackdrop): blocks without a
// difference on the scale show the backdrop, or kTieColour where they hold a tie (1 in `ties`;
// empty: none). A difference outside ties shows rather than a tie in the same block. Display
// values, R G B.
Image heatMapOverReference(const Image& backdrop, const Image& reference, const Image& variant,
                           double tolerance, const std::vector<std::uint8_t>& ties, int factor);

}  // namespace covariant
