#include "png_check.h"

#include <zlib.h>

#include <algorithm>
#include <initializer_list>
#include <limits>
#include <utility>
#include <vector>

namespace covariant {

namespace {

struct Header {
  std::uint32_t width = 0, height = 0;
  int depth = 0, colour = 0, interlace = 0;
};

// A pass of filtered image data: its row count and row length in bytes (filter byte included).
using Pass = std::pair<std::uint64_t, std::uint64_t>;

std::uint32_t bigEndian32(const std::string& bytes, std::size_t at) {
  std::uint32_t value = 0;
  for (std::size_t i = 0; i < 4; ++i)
    value = value << 8 | static_cast<unsigned char>(bytes[at + i]);
  return value;
}

// Bits per pixel of a colour type and bit depth, 0 for a combination PNG does not define.
int bitsPerPixel(int colour, int depth) {
  auto among = [depth](std::initializer_list<int> depths) {
    return std::find(depths.begin(), depths.end(), depth) != depths.end();
  };
  if (colour == 0) return among({1, 2, 4, 8, 16}) ? depth : 0;
  if (colour == 3) return among({1, 2, 4, 8}) ? depth : 0;
  const int channels = colour == 2 ? 3 : colour == 4 ? 2 : colour == 6 ? 4 : 0;
  return among({8, 16}) ? channels * depth : 0;
}

std::string readHeader(const std::string& body, Header& h) {
  if (body.size() != 13)
    return "its IHDR chunk has " + std::to_string(body.size()) + " bytes, not 13";
  h.width = bigEndian32(body, 0);
  h.height = bigEndian32(body, 4);
  h.depth = static_cast<unsigned char>(body[8]);
  h.colour = static_cast<unsigned char>(body[9]);
  h.interlace = static_cast<unsigned char>(body[12]);
  const bool sized =
      h.width > 0 && h.height > 0 && h.width <= 0x7fffffffu && h.height <= 0x7fffffffu;
  if (!sized || bitsPerPixel(h.colour, h.depth) == 0 || body[10] != 0 || body[11] != 0 ||
      h.interlace > 1)
    return "its IHDR chunk is invalid";
  return "";
}

// The passes of the image data: seven (Adam7) when interlaced, else one.
std::vector<Pass> passesOf(const Header& h) {
  static const int kAdam7[7][4] = {{0, 0, 8, 8}, {4, 0, 8, 8}, {0, 4, 4, 8}, {2, 0, 4, 4},
                                   {0, 2, 2, 4}, {1, 0, 2, 2}, {0, 1, 1, 2}};
  static const int kWhole[1][4] = {{0, 0, 1, 1}};
  const auto& passes = h.interlace ? kAdam7 : kWhole;
  const std::uint64_t bits = std::uint64_t(bitsPerPixel(h.colour, h.depth));
  std::vector<Pass> out;
  for (int p = 0; p < (h.interlace ? 7 : 1); ++p) {
    const int* a = passes[p];
    auto count = [](std::uint64_t size, int start, int step) {
      return size > std::uint64_t(start)
                 ? (size - std::uint64_t(start) + std::uint64_t(step) - 1) / std::uint64_t(step)
                 : 0;
    };
    const std::uint64_t columns = count(h.width, a[0], a[2]), rows = count(h.height, a[1], a[3]);
    if (columns > 0 && rows > 0) out.emplace_back(rows, 1 + (columns * bits + 7) / 8);
  }
  return out;
}

// Walks the rows' starts through the inflated bytes: the first unknown filter type, or -1.
class RowWalker {
 public:
  explicit RowWalker(std::vector<Pass> passes) : passes_(std::move(passes)) {
    for (const Pass& p : passes_) total_ += p.first * p.second;
    if (!passes_.empty()) rowsLeft_ = passes_[0].first;
  }
  std::uint64_t total() const { return total_; }

  int check(const unsigned char* bytes, std::uint64_t at, std::uint64_t count) {
    while (rowStart_ < at + count && pass_ < passes_.size()) {
      const int filter = bytes[rowStart_ - at];
      if (filter > 4) return filter;
      rowStart_ += passes_[pass_].second;
      if (--rowsLeft_ == 0 && ++pass_ < passes_.size()) rowsLeft_ = passes_[pass_].first;
    }
    return -1;
  }

 private:
  std::vector<Pass> passes_;
  std::uint64_t total_ = 0, rowStart_ = 0, rowsLeft_ = 0;
  std::size_t pass_ = 0;
};

std::string inflateRows(const std::string& data, RowWalker rows) {
  if (data.size() > std::numeric_limits<uInt>::max()) return "its image data is over 4 GiB";
  z_stream z{};
  if (inflateInit(&z) != Z_OK) return "its image data cannot be inflated";
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  std::vector<unsigned char> buffer(std::size_t{1} << 16);
  std::uint64_t at = 0;
  int status = Z_OK, filter = -1;
  while (at < rows.total() && status == Z_OK && filter < 0) {
    z.next_out = buffer.data();
    z.avail_out = static_cast<uInt>(buffer.size());
    status = inflate(&z, Z_NO_FLUSH);
    const std::uint64_t got = buffer.size() - z.avail_out;
    filter = rows.check(buffer.data(), at, got);
    at += got;
  }
  const std::string zlib = z.msg ? z.msg : "not a deflate stream";
  inflateEnd(&z);
  if (filter >= 0)
    return "its image data has a row of unknown filter type " + std::to_string(filter);
  if (status != Z_OK && status != Z_STREAM_END && status != Z_BUF_ERROR)
    return "its image data is corrupt (" + zlib + ")";
  if (at < rows.total())
    return "its image data ends after " + std::to_string(at) + " of the " +
           std::to_string(rows.total()) + " bytes its header needs";
  return "";
}

std::string chunkDamage(const std::string& bytes, std::size_t at, std::uint64_t length,
                        const std::string& type) {
  const bool critical = (type[0] & 0x20) == 0;  // ancillary chunks: libpng only warns
  const auto* data = reinterpret_cast<const Bytef*>(bytes.data() + at + 4);
  if (critical && crc32_z(0L, data, std::size_t(4 + length)) != bigEndian32(bytes, at + 8 + length))
    return "its " + type + " chunk at byte " + std::to_string(at) + " fails its CRC check";
  return "";
}

// The damage once the chunks reach IEND.
std::string imageDamage(const Header& h, bool palette, const std::string& data,
                        std::uint64_t maxPixels) {
  if (h.colour == 3 && !palette) return "it is a palette image without a PLTE chunk";
  if (data.empty()) return "it has no IDAT chunk";
  if (std::uint64_t(h.width) * h.height > maxPixels) return "";  // refused from the header
  return inflateRows(data, RowWalker(passesOf(h)));
}

std::string damaged(const std::string& why) {
  return why.empty() ? why : "is damaged: " + why;
}

std::string walkChunks(const std::string& bytes, std::uint64_t maxPixels) {
  std::size_t at = 8;
  Header header;
  bool palette = false;
  std::string data;
  while (at + 12 <= bytes.size()) {
    const std::uint64_t length = bigEndian32(bytes, at);
    const std::string type = bytes.substr(at + 4, 4);
    if (at + 12 + length > bytes.size())
      return "is truncated: its " + type + " chunk at byte " + std::to_string(at) +
             " runs past the end of its " + std::to_string(bytes.size()) + " bytes";
    if (std::string why = chunkDamage(bytes, at, length, type); !why.empty()) return damaged(why);
    const std::string body = bytes.substr(at + 8, length);
    if (at == 8 && type != "IHDR") return damaged("it does not start with an IHDR chunk");
    if (type == "IHDR" && at == 8)
      if (std::string why = readHeader(body, header); !why.empty()) return damaged(why);
    palette = palette || type == "PLTE";
    if (type == "IDAT") data += body;
    if (type == "IEND") return damaged(imageDamage(header, palette, data, maxPixels));
    at += 12 + length;
  }
  return "is truncated: it ends before its IEND chunk";
}

}  // namespace

std::string pngDamage(const std::string& bytes, std::uint64_t maxPixels) {
  const std::string why = walkChunks(bytes, maxPixels);
  return why.empty() ? why : "the PNG " + why;
}

}  // namespace covariant
