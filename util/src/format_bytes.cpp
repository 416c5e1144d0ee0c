#include <covariant/util/format_bytes.h>

#include <cstdio>
#include <limits>

namespace covariant {

std::string formatBytes(std::uint64_t bytes) {
  if (bytes == std::numeric_limits<std::uint64_t>::max()) return "unlimited";
  static const char* const kUnits[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double x = static_cast<double>(bytes);
  int unit = 0;
  while (x >= 1024.0 && unit < 6) {
    x /= 1024.0;
    ++unit;
  }
  char text[32];
  if (unit == 0)
    std::snprintf(text, sizeof text, "%llu B", static_cast<unsigned long long>(bytes));
  else
    std::snprintf(text, sizeof text, "%.1f %s", x, kUnits[unit]);
  return text;
}

std::string formatCount(std::uint64_t count, const std::string& singular,
                        const std::string& plural) {
  return std::to_string(count) + " " +
         (count == 1       ? singular
          : plural.empty() ? singular + "s"
                           : plural);
}

}  // namespace covariant
