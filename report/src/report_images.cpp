#include <covariant/report/report_images.h>

#include <covariant/renderer/difference_heat_map.h>
#include <covariant/renderer/image_output.h>
#include <covariant/renderer/image_reduce.h>

#include <OpenImageIO/strutil.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include <functional>

namespace covariant {

namespace {

constexpr int kColourBarWidth = 512, kColourBarHeight = 20;

std::string dataUri(const std::vector<unsigned char>& png) {
  const std::string bytes(png.begin(), png.end());
  return "data:image/png;base64," + OIIO::Strutil::base64_encode(bytes);
}

std::size_t referenceIndex(const ValidationReport& report) {
  for (std::size_t v = 0; v < report.imageNames.size(); ++v)
    if (report.imageNames[v] == report.reference) return v;
  throw std::invalid_argument("validation report without its reference image");
}

const Image& imageOf(const ValidationReport& report, const std::string& name) {
  for (std::size_t v = 0; v < report.imageNames.size(); ++v)
    if (report.imageNames[v] == name) return report.images[v];
  throw std::invalid_argument("validation report without the image of " + name);
}

// The brightness of an sRGB-encoded pixel, for the grey backdrop.
float luma(const float* srgb) {
  return 0.2126f * srgb[0] + 0.7152f * srgb[1] + 0.0722f * srgb[2];
}

// Pictures show 360 CSS pixels wide: more than twice that only makes the page slow and heavy.
constexpr int kMaxPageSide = 720;

int pageFactor(const Image& image) {
  return (std::max(image.width, image.height) + kMaxPageSide - 1) / kMaxPageSide;
}

// Per factor x factor block of the page: the largest difference outside ties (a tie pixel's is
// excused), and 1 where the block holds a tie. One pass over both images.
struct DifferenceBlocks {
  Image largest, ties;
};

DifferenceBlocks differenceBlocks(const Image& reference, const Image& variant,
                                  const std::vector<std::uint8_t>& ties, int factor) {
  const int width = (reference.width + factor - 1) / factor;
  const int height = (reference.height + factor - 1) / factor;
  DifferenceBlocks blocks{Image(width, height, {"Y"}), Image(width, height, {"Y"})};
  for (int y = 0; y < reference.height; ++y) {
    std::size_t p = static_cast<std::size_t>(y) * reference.width;
    const std::size_t row = static_cast<std::size_t>(y / factor) * width;
    for (int x0 = 0, b = 0; x0 < reference.width; x0 += factor, ++b)
      for (int x = x0; x < std::min(x0 + factor, reference.width); ++x, ++p)
        if (!ties.empty() && ties[p])
          blocks.ties.pixels[row + b] = 1.f;
        else
          blocks.largest.pixels[row + b] =
              std::max(blocks.largest.pixels[row + b], largestDifference(reference, variant, p));
  }
  return blocks;
}

// The pixels of `mask` (one byte per pixel of a `width`-wide image) inside `r`; empty stays empty.
std::vector<std::uint8_t> maskRegion(const std::vector<std::uint8_t>& mask, int width,
                                     const PixelRegion& r) {
  std::vector<std::uint8_t> out;
  if (mask.empty()) return out;
  for (int y = r.y; y < r.y + r.height; ++y)
    out.insert(out.end(), mask.begin() + std::ptrdiff_t(y) * width + r.x,
               mask.begin() + std::ptrdiff_t(y) * width + r.x + r.width);
  return out;
}

RegionCrop regionCrop(const Image& reference, const Image& variant, const VariantComparison& c,
                      double tolerance) {
  RegionCrop crop;
  const PixelRegion& r = c.worstRegion;
  crop.region = r;
  crop.zoom = std::max(1, kCropDisplaySide / std::max(r.width, r.height));
  crop.width = r.width * crop.zoom;
  crop.height = r.height * crop.zoom;
  auto zoom = [&](const Image& image, int factor) {
    return zoomedRegion(image, r.x, r.y, r.width, r.height, factor);
  };
  const Image referenceCut = zoom(reference, 1), variantCut = zoom(variant, 1);
  const Image display = displayImage(referenceCut);
  const Image heat = heatMapOverReference(dimmedBackdrop(display), referenceCut, variantCut,
                                          tolerance, maskRegion(c.ties, reference.width, r), 1);
  crop.reference =
      dataUri(encodePng(zoomedRegion(display, 0, 0, r.width, r.height, crop.zoom), false));
  crop.variant = dataUri(encodePng(zoom(variant, crop.zoom), true));
  crop.heatMap = dataUri(encodePng(zoomedRegion(heat, 0, 0, r.width, r.height, crop.zoom), false));
  return crop;
}

}  // namespace

Image dimmedBackdrop(const Image& display) {
  Image grey(display.width, display.height, {"Y"});
  for (std::size_t p = 0; p < grey.pixels.size(); ++p)
    grey.pixels[p] = kDimmedReference * luma(&display.pixels[p * 3]);
  return grey;
}

Image heatMapOverReference(const Image& backdrop, const Image& reference, const Image& variant,
                           double tolerance, const std::vector<std::uint8_t>& ties, int factor) {
  if (reference.width != variant.width || reference.height != variant.height ||
      reference.channelCount() < 3 || variant.channelCount() < 3 ||
      (!ties.empty() && ties.size() != reference.pixels.size() / reference.channelCount()))
    throw std::invalid_argument("heat map over the reference: images of different shapes");
  // The scale is monotonic: reducing the differences first takes a quarter of the logarithms.
  const DifferenceBlocks blocks = differenceBlocks(reference, variant, ties, factor);
  const Image t = scalePositions(blocks.largest, tolerance);
  const Image& tie = blocks.ties;
  const Image heat = heatMapColours(t);
  Image out(t.width, t.height, {"R", "G", "B"});
  for (std::size_t p = 0; p < t.pixels.size(); ++p) {
    float* o = &out.pixels[p * 3];
    for (int c = 0; c < 3; ++c)
      o[c] = t.pixels[p] > 0.f     ? heat.pixels[p * 3 + c]
             : tie.pixels[p] > 0.f ? kTieColour[c] / 255.f
                                   : backdrop.pixels[p];
  }
  return out;
}

ReportImages encodeReportImages(const ValidationReport& report) {
  const Image& reference = report.images[referenceIndex(report)];
  const int factor = pageFactor(reference);
  const Image referenceDisplay = displayImage(boxReduced(reference, factor));
  const Image backdrop = dimmedBackdrop(referenceDisplay);
  ReportImages images;
  images.width = backdrop.width;
  images.height = backdrop.height;
  images.colourBarWidth = kColourBarWidth;
  images.colourBarHeight = kColourBarHeight;
  const std::size_t n = report.variants.size();
  images.variants.resize(n);
  images.heatMaps.resize(n);
  images.crops.resize(n);
  // One job per picture: the pictures are independent.
  std::vector<std::function<void()>> jobs;
  jobs.emplace_back([&] { images.reference = dataUri(encodePng(referenceDisplay, false)); });
  jobs.emplace_back([&] {
    images.colourBar =
        dataUri(encodePng(heatMapColourBar(kColourBarWidth, kColourBarHeight), false));
  });
  for (std::size_t v = 0; v < n; ++v) {
    // Pointers by value: the jobs run after this loop.
    const VariantComparison* c = &report.variants[v];
    const Image* image = &imageOf(report, c->name);
    jobs.emplace_back([&, v, image] {
      images.variants[v] = dataUri(encodePng(boxReduced(*image, factor), true));
    });
    jobs.emplace_back([&, v, c, image] {
      const Image heat =
          heatMapOverReference(backdrop, reference, *image, report.tolerance, c->ties, factor);
      images.heatMaps[v] = dataUri(encodePng(heat, false));
    });
    if (c->status == VariantStatus::kFail && !c->worstRegion.empty())
      jobs.emplace_back([&, v, c, image] {
        images.crops[v] = regionCrop(reference, *image, *c, report.tolerance);
      });
  }
  tbb::parallel_for(std::size_t(0), jobs.size(), [&](std::size_t k) { jobs[k](); });
  return images;
}

}  // namespace covariant
