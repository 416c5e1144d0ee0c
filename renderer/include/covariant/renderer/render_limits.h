#pragma once

// The ranges `render`, `validate` and `bench` accept for their counts, checked before any work:
// TBB and Embree are never asked for 100,000 threads (Embree crashes), nor a pixel for more
// samples than its sums keep exact.

#include <covariant/renderer/limits.h>

namespace covariant {

// InputError at "--spp" unless 1 <= spp <= kMaxSamplesPerPixel.
void checkSamplesPerPixel(int spp);

// InputError at "--threads" unless 0 (all cores) <= threads <= kMaxThreads.
void checkThreadCount(int threads);

}  // namespace covariant
