#include <covariant/renderer/difference_heat_map.h>

#include <covariant/renderer/output_file.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace covariant {

namespace {

OIIO::ImageBuf wrapRgb(const Image& image) {
  const OIIO::ImageSpec spec(image.width, image.height, static_cast<int>(image.channelCount()),
                             OIIO::TypeDesc::FLOAT);
  // Read-only: OIIO wants a non-const pointer for wrapped buffers.
  const OIIO::ImageBuf wrapped(spec, const_cast<float*>(image.pixels.data()));
  const int rgb[] = {0, 1, 2};
  return OIIO::ImageBufAlgo::channels(wrapped, 3, rgb);
}

// Per pixel t in [0, 1]: where the largest channel difference sits on the log scale (NaN: 1).
OIIO::ImageBuf scalePositions(const Image& reference, const Image& variant, double tolerance) {
  if (reference.width != variant.width || reference.height != variant.height)
    throw std::invalid_argument("differenceHeatMap: images of different sizes");
  namespace IBA = OIIO::ImageBufAlgo;
  OIIO::ImageBuf largest = IBA::maxchan(IBA::absdiff(wrapRgb(reference), wrapRgb(variant)));
  if (largest.has_error()) throw std::runtime_error("heat map: " + largest.geterror());
  // OIIO has no logarithm operator: the log scale is applied here, pixel by pixel.
  const double low = std::max(tolerance, 1e-30) * std::pow(10.0, -kHeatMapDecadesBelow);
  const double decades = kHeatMapDecadesBelow + kHeatMapDecadesAbove;
  for (OIIO::ImageBuf::Iterator<float> it(largest); !it.done(); ++it) {
    const double d = it[0];
    const double t = std::isnan(d) ? 1.0 : (d > low ? std::log10(d / low) / decades : 0.0);
    it[0] = static_cast<float>(std::clamp(t, 0.0, 1.0));
  }
  return largest;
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

Image differenceHeatMap(const Image& reference, const Image& variant, double tolerance) {
  const OIIO::ImageBuf positions = scalePositions(reference, variant, tolerance);
  const Image heat = imageOf(inferno(positions), {"R", "G", "B"});
  std::vector<float> t(static_cast<std::size_t>(heat.width) * heat.height);
  positions.get_pixels(positions.roi(), OIIO::TypeDesc::FLOAT, t.data());
  Image out(heat.width, heat.height, {"R", "G", "B", "A"});
  for (std::size_t p = 0; p < t.size(); ++p) {
    std::copy_n(&heat.pixels[p * 3], 3, &out.pixels[p * 4]);
    out.pixels[p * 4 + 3] = t[p] > 0.f ? 1.f : 0.f;
  }
  return out;
}

Image heatMapColourBar(int width, int height) {
  OIIO::ImageBuf ramp(OIIO::ImageSpec(width, height, 1, OIIO::TypeDesc::FLOAT));
  for (OIIO::ImageBuf::Iterator<float> it(ramp); !it.done(); ++it)
    it[0] = width > 1 ? float(it.x()) / float(width - 1) : 0.f;
  return imageOf(inferno(ramp), {"R", "G", "B"});
}

void writeDifferenceHeatMap(const Image& reference, const Image& variant, double tolerance,
                            const std::string& path) {
  const OIIO::ImageBuf heat = inferno(scalePositions(reference, variant, tolerance));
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
