#include "report_images.h"

#include <covariant/renderer/difference_heat_map.h>
#include <covariant/renderer/image_output.h>

#include <OpenImageIO/strutil.h>
#include <tbb/parallel_for.h>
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

}  // namespace

Image heatMapOverReference(const Image& reference, const Image& variant, double tolerance,
                           const std::vector<std::uint8_t>& ties) {
  const Image heat = differenceHeatMap(reference, variant, tolerance);  // R G B A
  const Image backdrop = displayImage(reference);
  Image out(reference.width, reference.height, {"R", "G", "B"});
  const std::size_t pixels = static_cast<std::size_t>(reference.width) * reference.height;
  for (std::size_t p = 0; p < pixels; ++p) {
    float* o = &out.pixels[p * 3];
    if (!ties.empty() && ties[p]) {
      for (int c = 0; c < 3; ++c) o[c] = kTieColour[c] / 255.f;
      continue;
    }
    const float* h = &heat.pixels[p * 4];
    const float grey = kDimmedReference * luma(&backdrop.pixels[p * 3]);
    for (int c = 0; c < 3; ++c) o[c] = h[3] * h[c] + (1.f - h[3]) * grey;
  }
  return out;
}

ReportImages encodeReportImages(const ValidationReport& report) {
  const Image& reference = report.images[referenceIndex(report)];
  ReportImages images;
  images.width = reference.width;
  images.height = reference.height;
  images.colourBarWidth = kColourBarWidth;
  images.colourBarHeight = kColourBarHeight;
  const std::size_t n = report.variants.size();
  images.variants.resize(n);
  images.heatMaps.resize(n);
  // One job per picture: PNG compression is the cost, and the pictures are independent.
  std::vector<std::function<void()>> jobs;
  jobs.emplace_back([&] { images.reference = dataUri(encodePng(reference, true)); });
  jobs.emplace_back([&] {
    images.colourBar =
        dataUri(encodePng(heatMapColourBar(kColourBarWidth, kColourBarHeight), false));
  });
  for (std::size_t v = 0; v < n; ++v) {
    const VariantComparison& c = report.variants[v];
    jobs.emplace_back(
        [&, v] { images.variants[v] = dataUri(encodePng(imageOf(report, c.name), true)); });
    jobs.emplace_back([&, v] {
      const Image heat =
          heatMapOverReference(reference, imageOf(report, c.name), report.tolerance, c.ties);
      images.heatMaps[v] = dataUri(encodePng(heat, false));
    });
  }
  tbb::parallel_for(std::size_t(0), jobs.size(), [&](std::size_t k) { jobs[k](); });
  return images;
}

}  // namespace covariant
