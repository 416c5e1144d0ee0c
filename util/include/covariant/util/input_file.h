#pragma once

// Reading a whole input file (a scene, an OBJ mesh) with a cap on what it may hold, so that an
// input that never ends (/dev/zero, /dev/urandom, a symbolic link to one) is an error and not an
// endless allocation. Pipes and devices are read like files, so a scene from process
// substitution (`covariant render <(generate)`) works, but at most kMaxStreamInputBytes of it.

#include <cstdint>
#include <string>

namespace covariant {

constexpr std::uint64_t kMaxStreamInputBytes = std::uint64_t{256} << 20;

// The whole file. InputError when it does not exist, is a folder or cannot be opened or read;
// ResourceError when it holds more than maxBytes (a regular file says so before anything is
// read), or, for a pipe or device, more than the smaller of maxBytes and kMaxStreamInputBytes.
std::string readInputFile(const std::string& path, std::uint64_t maxBytes);

// The extension of `path` in lower case, with its dot (".obj"); empty when it has none.
std::string fileExtension(const std::string& path);

}  // namespace covariant
