#pragma once

#include <cstdint>
#include <string>

namespace covariant {

// "512 B", "3.0 KiB", "1.2 GiB" ...; the largest uint64 (no limit) reads "unlimited". The one
// byte formatter of every message about sizes and memory.
std::string formatBytes(std::uint64_t bytes);

}  // namespace covariant
