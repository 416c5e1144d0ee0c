#pragma once

// How much memory this process can still take, probed before work that needs a lot of it, so that
// too large a job fails with ResourceError (exit 3) instead of dying in the middle (Linux
// overcommits: a failing allocation usually means the OOM killer, not bad_alloc).

#include <cstdint>
#include <string>

namespace covariant {

// Bytes this process can still allocate: the smallest of the memory the kernel calls available
// (MemAvailable in /proc/meminfo, else sysconf(_SC_AVPHYS_PAGES)), the headroom under RLIMIT_AS,
// and the headroom under the cgroup memory limit (containers).
std::uint64_t availableMemoryBytes();

// Throws ResourceError "<what> needs about 4.1 GiB, more than the 3.2 GiB available" when
// `bytes` exceeds `available`.
void requireMemory(std::uint64_t bytes, const std::string& what, std::uint64_t available);
void requireMemory(std::uint64_t bytes, const std::string& what);  // against availableMemoryBytes()

}  // namespace covariant
