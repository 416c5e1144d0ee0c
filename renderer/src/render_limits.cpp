#include <covariant/renderer/render_limits.h>

#include <covariant/util/input_error.h>

#include <string>

namespace covariant {

void checkSamplesPerPixel(int spp) {
  if (spp < 1 || spp > kMaxSamplesPerPixel)
    throw InputError(
        "--spp", "samples per pixel must be between 1 and " + std::to_string(kMaxSamplesPerPixel));
}

void checkThreadCount(int threads) {
  if (threads < 0 || threads > kMaxThreads)
    throw InputError("--threads", "thread count must be between 0 (all cores) and " +
                                      std::to_string(kMaxThreads));
}

}  // namespace covariant
