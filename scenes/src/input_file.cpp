#include <covariant/scenes/input_file.h>

#include <covariant/scenes/file_source.h>

namespace covariant {

std::string readInputFile(const std::string& path, std::uint64_t maxBytes) {
  return fileSource().read(path, maxBytes);
}

}  // namespace covariant
