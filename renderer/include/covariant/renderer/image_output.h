#pragma once

#include <covariant/renderer/image.h>
#include <covariant/renderer/tone_mapping.h>
#include <string>
#include <vector>

namespace covariant {

// What an output gets done to its R, G, B (and A) before it is written. Unset `toneMap`: the format
// decides, PBR Neutral for 8-bit display formats and none (linear) for float formats.
struct DisplayMapping {
  double exposure = 0.0;  // EV: R, G, B scaled by 2^exposure
  std::optional<ToneMap> toneMap;
  // R, G, B are display values already (false-colour AOV pictures): no exposure, no tone map, no
  // sRGB encoding.
  bool displayReferred = false;
};

// Throws InputError (exit 2) unless `path` can be written: a format OpenImageIO knows by the
// extension, an existing writable folder, and (for extra channels) a format that can hold them.
// Called before rendering, so that no work is wasted on an output that cannot be written.
void checkOutputPath(const std::string& path, bool needsExtraChannels = false);

// True for formats stored as 8-bit display values (PNG, JPEG ...): written tone mapped (PBR
// Neutral unless `DisplayMapping` says otherwise) and sRGB-encoded. Float formats (EXR, HDR, PFM,
// TIFF) get the linear values unless an exposure or a tone map is asked for.
bool isDisplayFormat(const std::string& path);

// Writes to a temporary file in the target folder and renames it into place, so that a failure
// never leaves a partial file nor touches an existing one. Throws InputError / std::runtime_error.
// `mapping` applies to R, G, B only; AOV channels are written as they are. An image's A channel
// goes into formats that hold alpha (EXR, PNG, TIFF, TGA), except into an 8-bit output of an
// image with an opaque background (Image::opaqueBackground), which is written opaque.
void writeImage(const Image& image, const std::string& path, const DisplayMapping& mapping = {});

// R, G, B of a linear image as display values, what writeImage stores in an 8-bit output such as
// PNG by default: tone mapped with PBR Neutral and sRGB-encoded.
Image displayImage(const Image& linear);

// The bytes of an 8-bit RGB PNG of the image's first three channels, made in memory (for data
// URIs): `linear` values are mapped as displayImage does, others are display values already.
std::vector<unsigned char> encodePng(const Image& image, bool linear);

// Reads an image (tests and tools); channels named as in the file.
Image readImage(const std::string& path);

}  // namespace covariant
