#pragma once

#include <cstdint>
#include <string>

namespace covariant {

// "512 B", "3.0 KiB", "1.2 GiB" ...; the largest uint64 (no limit) reads "unlimited". The one
// byte formatter of every message about sizes and memory.
std::string formatBytes(std::uint64_t bytes);

// "1 instance", "0 instances", "219 instances": a count and its noun, plural unless the count is
// 1 (`plural` when adding "s" is wrong). Every message that prints a count says it this way.
std::string formatCount(std::uint64_t count, const std::string& singular,
                        const std::string& plural = "");

}  // namespace covariant
