#include <covariant/util/available_memory.h>

#include <covariant/util/format_bytes.h>
#include <covariant/util/input_error.h>

#include <sys/resource.h>
#include <unistd.h>
#include <algorithm>
#include <fstream>
#include <limits>

namespace covariant {

namespace {

constexpr std::uint64_t kUnlimited = std::numeric_limits<std::uint64_t>::max();

// First number of a one-line file such as /sys/fs/cgroup/memory.max ("max" reads as none).
bool readNumber(const char* path, std::uint64_t& value) {
  std::ifstream in(path);
  unsigned long long x = 0;
  if (!(in >> x)) return false;
  value = x;
  return true;
}

std::uint64_t memAvailable() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  unsigned long long kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit)
    if (key == "MemAvailable:") return static_cast<std::uint64_t>(kib) * 1024u;
  const long pages = sysconf(_SC_AVPHYS_PAGES), size = sysconf(_SC_PAGESIZE);
  if (pages > 0 && size > 0)
    return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(size);
  return kUnlimited;
}

std::uint64_t addressSpaceHeadroom() {
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return kUnlimited;
  std::uint64_t pages = 0;
  std::ifstream statm("/proc/self/statm");  // first field: virtual size in pages
  unsigned long long vm = 0;
  if (statm >> vm) pages = vm;
  const std::uint64_t used = pages * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
  return limit.rlim_cur > used ? limit.rlim_cur - used : 0;
}

// Inside a container the own cgroup is mounted at the root (cgroup namespaces); v2, then v1.
std::uint64_t cgroupHeadroom() {
  std::uint64_t max = 0, current = 0;
  if ((readNumber("/sys/fs/cgroup/memory.max", max) &&
       readNumber("/sys/fs/cgroup/memory.current", current)) ||
      (readNumber("/sys/fs/cgroup/memory/memory.limit_in_bytes", max) &&
       readNumber("/sys/fs/cgroup/memory/memory.usage_in_bytes", current)))
    return max > current ? max - current : 0;
  return kUnlimited;  // no limit file, or "max"
}

}  // namespace

std::uint64_t availableMemoryBytes() {
  return std::min({memAvailable(), addressSpaceHeadroom(), cgroupHeadroom()});
}

void requireMemory(std::uint64_t bytes, const std::string& what, std::uint64_t available) {
  if (bytes <= available) return;
  throw ResourceError(what + " needs about " + formatBytes(bytes) + ", more than the " +
                      formatBytes(available) + " available");
}

void requireMemory(std::uint64_t bytes, const std::string& what) {
  requireMemory(bytes, what, availableMemoryBytes());
}

}  // namespace covariant
