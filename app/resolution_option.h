#pragma once

#include <string>

namespace covariant {

// Parses the --resolution option "WxH" (imageSizeProblem: each side 1..16384, 2^26 pixels); throws
// InputError naming the option.
void parseResolution(const std::string& text, int& width, int& height);

}  // namespace covariant
