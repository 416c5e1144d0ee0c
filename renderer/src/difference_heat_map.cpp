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

}  // namespace

void writeDifferenceHeatMap(const Image& reference, const Image& variant, double tolerance,
                            const std::string& path) {
  if (reference.width != variant.width || reference.height != variant.height)
    throw std::invalid_argument("writeDifferenceHeatMap: images of different sizes");
  namespace IBA = OIIO::ImageBufAlgo;
  OIIO::ImageBuf largest = IBA::maxchan(IBA::absdiff(wrapRgb(reference), wrapRgb(variant)));
  if (largest.has_error()) throw std::runtime_error(path + ": " + largest.geterror());

  // OIIO has no logarithm operator: the log scale is applied here, pixel by pixel.
  const double low = std::max(tolerance, 1e-30) * std::pow(10.0, -kHeatMapDecadesBelow);
  const double decades = kHeatMapDecadesBelow + kHeatMapDecadesAbove;
  for (OIIO::ImageBuf::Iterator<float> it(largest); !it.done(); ++it) {
    const double d = it[0];
    const double t = std::isnan(d) ? 1.0 : (d > low ? std::log10(d / low) / decades : 0.0);
    it[0] = static_cast<float>(std::clamp(t, 0.0, 1.0));
  }
  const OIIO::ImageBuf heat = IBA::color_map(largest, 0, "inferno");
  if (heat.has_error()) throw std::runtime_error(path + ": " + heat.geterror());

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
