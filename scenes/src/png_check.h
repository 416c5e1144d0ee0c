#pragma once

// A PNG file's structure checked before libpng decodes it: libpng's error path through
// OpenImageIO prints a line of its own ("libpng error: ...") and leaks its message under
// LeakSanitizer, so damage it would report is found here first and reported once, cleanly.

#include <cstdint>
#include <string>

namespace covariant {

// Why the PNG in `bytes` cannot be decoded, or "": chunks running past the end or not reaching
// IEND, a critical chunk failing its CRC, an invalid or missing IHDR, a palette image without
// PLTE, no IDAT, image data that is not a deflate stream, ends early or has a row with an
// unknown filter type. The image data is inflated in pieces (constant memory) only when the
// header's size is within `maxPixels`; the decoder refuses a larger one from its header.
std::string pngDamage(const std::string& bytes, std::uint64_t maxPixels);

}  // namespace covariant
