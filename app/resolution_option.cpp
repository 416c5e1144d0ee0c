#include "resolution_option.h"

#include <covariant/scenes/image_size.h>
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
  const std::string problem = imageSizeProblem(width, height);
  if (!problem.empty()) throw InputError("--resolution", problem);
}

}  // namespace covariant
