#include <covariant/renderer/image_output.h>

#include <covariant/renderer/tone_mapping.h>
#include <covariant/util/input_error.h>
#include <covariant/util/input_file.h>
#include <covariant/util/output_file.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace covariant {

namespace fs = std::filesystem;

namespace {

float srgbEncode(float linear) {
  const float x = std::clamp(linear, 0.f, 1.f);
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.f / 2.4f) - 0.055f;
}

// R, G, B of every pixel scaled by 2^exposure and tone mapped, in place; the other channels as
// they were.
void mapColours(std::vector<float>& data, int channels, const DisplayMapping& mapping,
                std::optional<ToneMap> toneMap) {
  const float scale = static_cast<float>(std::exp2(mapping.exposure));
  if (scale == 1.f && !toneMap) return;
  for (std::size_t p = 0; p + channels <= data.size(); p += channels) {
    glm::vec3 colour = glm::vec3(data[p], data[p + 1], data[p + 2]) * scale;
    if (toneMap) colour = applyToneMap(*toneMap, colour);
    std::copy_n(&colour.x, 3, &data[p]);
  }
}

// The first `channels` channels of every pixel.
std::vector<float> firstChannels(const Image& image, int channels) {
  std::vector<float> data(static_cast<std::size_t>(image.width) * image.height * channels);
  for (std::size_t p = 0, n = static_cast<std::size_t>(image.width) * image.height; p < n; ++p)
    std::copy_n(&image.pixels[p * image.channelCount()], channels, &data[p * channels]);
  return data;
}

// Display values in [0, 1] as 8-bit codes, rounded as OIIO rounds them (NaN: 0). Done here
// because OIIO's own float conversion cost more than the PNG encoding that follows it.
std::vector<unsigned char> quantized(const std::vector<float>& display) {
  std::vector<unsigned char> codes(display.size());
  std::transform(display.begin(), display.end(), codes.begin(), [](float x) {
    const float v = x * 255.f + 0.5f;
    return static_cast<unsigned char>(v >= 255.f ? 255.f : v > 0.f ? v : 0.f);
  });
  return codes;
}

}  // namespace

bool isDisplayFormat(const std::string& path) {
  const std::string ext = fileExtension(path);
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tga" ||
         ext == ".ppm" || ext == ".pnm" || ext == ".gif" || ext == ".webp";
}

void checkOutputPath(const std::string& path, bool needsExtraChannels) {
  if (path.empty()) throw InputError("", "image output path is empty");
  if (fileExtension(path).empty())
    throw InputError(path,
                     "output has no extension, so its format is unknown (use .png, .exr ...)");
  auto output = OIIO::ImageOutput::create(path);
  if (!output)
    throw InputError(path, "no image format for extension '" + fileExtension(path) + "'");
  if (needsExtraChannels && fileExtension(path) != ".exr")
    throw InputError(path, "AOV channels need an OpenEXR output (.exr)");
  checkWritableTarget(path);
}

namespace {

bool holdsAlpha(const std::string& path) {
  auto output = OIIO::ImageOutput::create(path);
  return output && output->supports("alpha");
}

// 8-bit formats store colour unassociated from alpha: an edge pixel's colour is the surface's,
// not its blend with black, before the tone map and the sRGB encoding.
void unassociateAlpha(std::vector<float>& data, int channels) {
  for (std::size_t p = 0; p + channels <= data.size(); p += channels)
    if (data[p + 3] > 0.f)
      for (int c = 0; c < 3; ++c) data[p + c] /= data[p + 3];
}

}  // namespace

void writeImage(const Image& image, const std::string& path, const DisplayMapping& mapping) {
  const bool hasAlpha = image.channelCount() > 3 && image.channels[3] == "A";
  const std::size_t colourChannels = hasAlpha ? 4 : 3;
  checkOutputPath(path, image.channelCount() > colourChannels);
  const bool display = isDisplayFormat(path);
  const bool alpha = hasAlpha && !(display && image.opaqueBackground) && holdsAlpha(path);
  const int channels = image.channelCount() > colourChannels
                           ? static_cast<int>(image.channelCount())
                           : (alpha ? 4 : 3);
  OIIO::ImageSpec spec(image.width, image.height, channels,
                       display ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  spec.channelnames.assign(image.channels.begin(), image.channels.begin() + channels);
  spec.alpha_channel = alpha ? 3 : -1;
  if (!display) spec.attribute("compression", "zip");
  if (display && alpha) spec.attribute("oiio:UnassociatedAlpha", 1);

  std::vector<float> data = firstChannels(image, channels);
  if (display && alpha) unassociateAlpha(data, channels);
  if (!mapping.displayReferred)
    mapColours(data, channels, mapping,
               display ? mapping.toneMap.value_or(ToneMap::kPbrNeutral) : mapping.toneMap);
  if (display && !mapping.displayReferred)
    for (std::size_t p = 0; p < data.size(); p += channels)
      for (int c = 0; c < 3; ++c) data[p + c] = srgbEncode(data[p + c]);

  const std::string temporary = temporarySibling(path);
  auto output = OIIO::ImageOutput::create(temporary);
  if (!output) throw std::runtime_error(path + ": cannot create an image writer");
  bool ok = output->open(temporary, spec) &&
            output->write_image(OIIO::TypeDesc::FLOAT, data.data()) && output->close();
  if (!ok) {
    const std::string message = output->geterror();
    std::error_code ec;
    fs::remove(temporary, ec);
    throw std::runtime_error(path + ": writing failed: " + message);
  }
  commitTemporary(temporary, path);
}

Image displayImage(const Image& linear) {
  Image display(linear.width, linear.height, {"R", "G", "B"});
  display.pixels = firstChannels(linear, 3);
  const DisplayMapping mapping;
  mapColours(display.pixels, 3, mapping, mapping.toneMap.value_or(ToneMap::kPbrNeutral));
  std::transform(display.pixels.begin(), display.pixels.end(), display.pixels.begin(), srgbEncode);
  return display;
}

std::vector<unsigned char> encodePng(const Image& image, bool linear) {
  if (image.channelCount() < 3) throw std::invalid_argument("encodePng: fewer than 3 channels");
  OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
  // Measured on the showcase report's pictures: libpng's adaptive filter choice took three
  // times as long as deflate itself and made them no smaller (PNG_FILTER_NONE instead); zlib
  // level 3 takes half the time of the default 6 for a quarter more bytes.
  spec.attribute("png:filter", 0x08);
  spec.attribute("png:compressionLevel", 3);
  const std::vector<unsigned char> data =
      quantized(linear ? displayImage(image).pixels : firstChannels(image, 3));
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput memory(bytes);
  auto output = OIIO::ImageOutput::create("png");
  bool ok = output && output->set_ioproxy(&memory) && output->open("memory.png", spec) &&
            output->write_image(OIIO::TypeDesc::UINT8, data.data()) && output->close();
  if (!ok)
    throw std::runtime_error("encoding a PNG in memory failed: " +
                             (output ? output->geterror() : OIIO::geterror()));
  return bytes;
}

Image readImage(const std::string& path) {
  auto input = OIIO::ImageInput::open(path);
  if (!input) throw InputError(path, "cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = input->spec();
  Image image(spec.width, spec.height,
              std::vector<std::string>(spec.channelnames.begin(), spec.channelnames.end()));
  if (!input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data()))
    throw InputError(path, "cannot read image: " + input->geterror());
  return image;
}

}  // namespace covariant
