#pragma once

#include <cstddef>
#include <string>

namespace covariant {

// FILE:LINE:COL of byte `offset` (0-based) of `text`; the column counts UTF-8 code points from 1.
// An empty `file` reads "<string>". Shared by the JSON and glTF loaders' syntax errors.
std::string textLocation(const std::string& file, const std::string& text, std::size_t offset);

}  // namespace covariant
