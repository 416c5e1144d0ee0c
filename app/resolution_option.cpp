#include "resolution_option.h"

#include <covariant/util/input_error.h>

#include <regex>

namespace covariant {

void parseResolution(const std::string& text, int& width, int& height) {
  static const std::regex pattern(R"((\d{1,6})[xX](\d{1,6}))");
  std::smatch m;
  if (!std::regex_match(text, m, pattern))
    throw InputError("--resolution", "expected WxH, e.g. 640x480, got '" + text + "'");
  width = std::stoi(m[1]);
  height = std::stoi(m[2]);
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw InputError("--resolution", "each side must be between 1 and 16384, got '" + text + "'");
}

}  // namespace covariant
