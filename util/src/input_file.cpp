#include <covariant/util/input_file.h>

#include <covariant/util/file_source.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace covariant {

std::string readInputFile(const std::string& path, std::uint64_t maxBytes) {
  return fileSource().read(path, maxBytes);
}

std::string fileExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace covariant
