#pragma once

// Where a JSON pointer is in the text of a document, for the line and column of meaning errors.
// Found only when an error is reported, by a second, DOM-free pass over the text: keeping an
// offset per value of a huge scene would cost more memory than the scene.

#include <cstddef>
#include <string>

namespace covariant {

// The byte offset (0-based) of the value at `pointer` in the valid JSON `text`, or of the key of
// the member it names; of the deepest existing value on its path when it names nothing.
std::size_t jsonPointerOffset(const std::string& text, const std::string& pointer);

// "FILE:LINE:COL: /pointer" of `pointer` in `text`.
std::string pointerLocation(const std::string& file, const std::string& text,
                            const std::string& pointer);

}  // namespace covariant
