#include <covariant/geometry/input_file.h>

#include <covariant/geometry/input_error.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace covariant {

namespace {

std::string mebibytes(std::uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return text;
}

}  // namespace

std::string readInputFile(const std::string& path, std::uint64_t maxBytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw InputError(path, "no such file");
  if (fs::is_directory(status)) throw InputError(path, "is a folder, not a file");
  const bool regular = fs::is_regular_file(status);
  if (regular) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > maxBytes)
      throw ResourceError(path + ": the file is " + mebibytes(size) + ", more than the " +
                          mebibytes(maxBytes) + " that can be read here");
  }
  const std::uint64_t cap = regular ? maxBytes : std::min(maxBytes, kMaxStreamInputBytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::string("cannot be opened: ") + std::strerror(errno));
  std::string bytes;
  char chunk[1 << 16];
  while (in) {
    in.read(chunk, sizeof chunk);
    const std::streamsize got = in.gcount();
    if (got <= 0) break;
    if (bytes.size() + static_cast<std::uint64_t>(got) > cap)
      throw ResourceError(path + ": holds more than " + mebibytes(cap) +
                          (regular ? std::string(" (it grew while being read)")
                                   : std::string(", the most read from a pipe or device")));
    bytes.append(chunk, static_cast<std::size_t>(got));
  }
  if (in.bad()) throw InputError(path, std::string("read failed: ") + std::strerror(errno));
  return bytes;
}

}  // namespace covariant
