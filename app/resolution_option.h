#pragma once

#include <string>

namespace covariant {

// Parses the --resolution option "WxH" (each side 1..16384); throws InputError naming the option.
void parseResolution(const std::string& text, int& width, int& height);

}  // namespace covariant
