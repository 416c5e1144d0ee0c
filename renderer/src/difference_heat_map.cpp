#include <covariant/renderer/difference_heat_map.h>

#include <covariant/renderer/output_file.h>

#include "image_buf.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace covariant {

namespace {

// The largest channel difference of R, G, B at pixel `p`; NaN if any channel's is.
double largestDifference(const Image& a, const Image& b, std::size_t p) {
  double d = 0.0;
  for (std::size_t c = 0; c < 3; ++c) {
    const double e = std::abs(double(a.pixels[p * a.channelCount() + c]) -
                              double(b.pixels[p * b.channelCount() + c]));
    if (std::isnan(e)) return e;
    d = std::max(d, e);
  }
  return d;
}

OIIO::ImageBuf inferno(const OIIO::ImageBuf& positions) {
  OIIO::ImageBuf heat = OIIO::ImageBufAlgo::color_map(positions, 0, "inferno");
  if (heat.has_error()) throw std::runtime_error("heat map: " + heat.geterror());
  return heat;
}

Image imageOf(const OIIO::ImageBuf& buffer, std::vector<std::string> channels) {
  const OIIO::ImageSpec& spec = buffer.spec();
  Image image(spec.width, spec.height, std::move(channels));
  OIIO::ROI roi = buffer.roi();
  roi.chend = static_cast<int>(image.channelCount());
  buffer.get_pixels(roi, OIIO::TypeDesc::FLOAT, image.pixels.data());
  return image;
}

}  // namespace

// One pass by hand: OIIO has no logarithm operator, and its absdiff and maxchan would first make
// two image-sized copies (a tenth of a second a variant at 1024 x 1024).
Image differenceScalePositions(const Image& reference, const Image& variant, double tolerance) {
  if (reference.width != variant.width || reference.height != variant.height)
    throw std::invalid_argument("heat map: images of different sizes");
  if (reference.channelCount() < 3 || variant.channelCount() < 3)
    throw std::invalid_argument("heat map: fewer than 3 channels");
  const double low = std::max(tolerance, 1e-30) * std::pow(10.0, -kHeatMapDecadesBelow);
  const double decades = kHeatMapDecadesBelow + kHeatMapDecadesAbove;
  Image positions(reference.width, reference.height, {"Y"});
  for (std::size_t p = 0; p < positions.pixels.size(); ++p) {
    const double d = largestDifference(reference, variant, p);
    const double t = std::isnan(d) ? 1.0 : (d > low ? std::log10(d / low) / decades : 0.0);
    positions.pixels[p] = static_cast<float>(std::clamp(t, 0.0, 1.0));
  }
  return positions;
}

Image heatMapColours(const Image& positions) {
  return imageOf(inferno(wrapImage(positions)), {"R", "G", "B"});
}

Image heatMapColourBar(int width, int height) {
  OIIO::ImageBuf ramp(OIIO::ImageSpec(width, height, 1, OIIO::TypeDesc::FLOAT));
  for (OIIO::ImageBuf::Iterator<float> it(ramp); !it.done(); ++it)
    it[0] = width > 1 ? float(it.x()) / float(width - 1) : 0.f;
  return imageOf(inferno(ramp), {"R", "G", "B"});
}

void writeDifferenceHeatMap(const Image& reference, const Image& variant, double tolerance,
                            const std::string& path) {
  const Image positions = differenceScalePositions(reference, variant, tolerance);
  const OIIO::ImageBuf heat = inferno(wrapImage(positions));
  checkWritableTarget(path);
  const std::string temporary = temporarySibling(path);
  if (!heat.write(temporary, OIIO::TypeDesc::UINT8)) {
    std::error_code ec;
    std::filesystem::remove(temporary, ec);
    throw std::runtime_error(path + ": writing failed: " + heat.geterror());
  }
  commitTemporary(temporary, path);
}

}  // namespace covariant
