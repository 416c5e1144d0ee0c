#include "text_location.h"

#include <algorithm>

namespace covariant {

std::string textLocation(const std::string& file, const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1, lineStart = 0;
  for (std::size_t i = 0; i < offset; ++i)
    if (text[i] == '\n') {
      ++line;
      lineStart = i + 1;
    }
  std::size_t column = 1;
  for (std::size_t i = lineStart; i < offset; ++i)
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) ++column;
  return (file.empty() ? std::string("<string>") : file) + ":" + std::to_string(line) + ":" +
         std::to_string(column);
}

}  // namespace covariant
