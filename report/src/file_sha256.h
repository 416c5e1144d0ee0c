#pragma once

#include <string>

namespace covariant {

// The SHA-256 of the file's bytes as 64 lowercase hex digits (OpenSSL's EVP digest), so that a
// report names exactly the scene it was made from. Throws InputError if the file cannot be read.
std::string fileSha256(const std::string& path);

}  // namespace covariant
