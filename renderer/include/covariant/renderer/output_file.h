#pragma once

#include <string>

namespace covariant {

// Throws InputError (exit 2) unless `path` names a file that can be created in an existing,
// writable folder.
void checkWritableTarget(const std::string& path);

// A fresh name in the folder of `path`, hidden, keeping the extension (formats go by it).
std::string temporarySibling(const std::string& path);

// Moves a finished temporary file onto `path` in one rename; removes it on failure.
void commitTemporary(const std::string& temporary, const std::string& path);

// Writes `bytes` to `path` through a temporary sibling and a rename: readers never see a
// partial file, and a failure leaves an existing `path` untouched.
void writeFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace covariant
