#include "difference_locations.h"

#include <covariant/geometry/transform_class.h>
#include <covariant/renderer/difference_heat_map.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace covariant {

namespace {

// One channel: 1 over the tolerance, 2 a NaN or infinite difference, 0 neither. Identical
// infinities and two NaNs are no difference; the comparison is in double, as compare's.
int channelDifference(float a, float b, double tolerance) {
  if (std::isfinite(a) && std::isfinite(b)) return std::abs(double(a) - double(b)) > tolerance;
  const bool same = a == b || (std::isnan(a) && std::isnan(b));
  return same ? 0 : 2;
}

// The distinct instances the samples of pixel (i, j) hit, SampleHit::kMissed for misses.
void instancesOfPixel(const HitRecords& records, int i, int j, std::vector<std::uint32_t>& out) {
  out.clear();
  for (int s = 0; s < records.spp(); ++s) {
    const std::uint32_t instance = records.hit(i, j, s).instance;
    if (std::find(out.begin(), out.end(), instance) == out.end()) out.push_back(instance);
  }
}

}  // namespace

OverTolerance overTolerance(const Image& reference, const Image& variant, double tolerance,
                            const std::vector<std::uint8_t>& ties) {
  const std::size_t pixels = static_cast<std::size_t>(reference.width) * reference.height;
  const std::size_t ca = reference.channelCount(), cb = variant.channelCount();
  OverTolerance result;
  result.mask.assign(pixels, 0);
  for (std::size_t p = 0; p < pixels; ++p) {
    if (!ties.empty() && ties[p]) continue;
    int worst = 0;
    for (std::size_t c = 0; c < 3; ++c)
      worst = std::max(worst, channelDifference(reference.pixels[p * ca + c],
                                                variant.pixels[p * cb + c], tolerance));
    result.mask[p] = worst > 0;
    result.pixels += worst > 0;
    result.nonFinite += worst == 2;
  }
  return result;
}

PixelRegion worstRegionOf(const std::vector<std::uint8_t>& mask, int width, int height) {
  const int side = std::min({kWorstRegionSide, width, height});
  const int cell = std::max(1, side / 2);
  const int columns = (width + cell - 1) / cell, rows = (height + cell - 1) / cell;
  std::vector<std::uint64_t> counts(static_cast<std::size_t>(columns) * rows, 0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      counts[static_cast<std::size_t>(y / cell) * columns + x / cell] +=
          mask[static_cast<std::size_t>(y) * width + x];
  // Windows of 2 x 2 cells (one cell where the image is a single cell wide or high).
  const int spanX = std::min(2, columns), spanY = std::min(2, rows);
  std::uint64_t best = 0;
  PixelRegion region;
  for (int r = 0; r + spanY <= rows; ++r)
    for (int c = 0; c + spanX <= columns; ++c) {
      std::uint64_t sum = 0;
      for (int dy = 0; dy < spanY; ++dy)
        for (int dx = 0; dx < spanX; ++dx)
          sum += counts[static_cast<std::size_t>(r + dy) * columns + c + dx];
      if (sum <= best) continue;
      best = sum;
      // The window's side, shifted back inside the image at the right and bottom edges.
      region.x = std::max(0, std::min(c * cell, width - side));
      region.y = std::max(0, std::min(r * cell, height - side));
      region.width = region.height = side;
    }
  return region;
}

void locateDifferences(VariantComparison& c, const Scene& scene, const HitRecords& records,
                       const Image& reference, const Image& variant,
                       const std::vector<std::uint8_t>& overTolerance) {
  c.instancesOverTolerance.clear();
  c.backgroundPixelsOverTolerance = 0;
  if (records.empty()) return;
  std::unordered_map<std::uint32_t, InstanceDifference> found;
  std::vector<std::uint32_t> seen;
  for (int j = 0; j < records.height(); ++j)
    for (int i = 0; i < records.width(); ++i) {
      const std::size_t p = static_cast<std::size_t>(j) * records.width() + i;
      if (!overTolerance[p]) continue;
      instancesOfPixel(records, i, j, seen);
      if (seen.size() == 1 && seen[0] == SampleHit::kMissed) ++c.backgroundPixelsOverTolerance;
      const double error = largestDifference(reference, variant, p);
      for (const std::uint32_t instance : seen) {
        if (instance == SampleHit::kMissed) continue;
        InstanceDifference& d = found[instance];
        d.instance = instance;
        ++d.pixels;
        d.maxAbsError = std::max(d.maxAbsError, error);
      }
    }
  for (auto& [instance, d] : found) {
    d.pointer = scene.pointerOf(instance);
    d.name = scene.nameOf(instance);
    d.conditionNumber = conditionNumber(scene.instances[instance].worldFromObject.A);
    c.instancesOverTolerance.push_back(std::move(d));
  }
  std::sort(c.instancesOverTolerance.begin(), c.instancesOverTolerance.end(),
            [](const InstanceDifference& a, const InstanceDifference& b) {
              return a.pixels != b.pixels ? a.pixels > b.pixels : a.instance < b.instance;
            });
}

}  // namespace covariant
