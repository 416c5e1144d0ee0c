#pragma once

namespace covariant {

// What the renderer accepts: Embree crashes when asked for 100,000 threads, and a pixel's sums
// stay exact up to 65,536 samples.
constexpr int kMaxSamplesPerPixel = 65536;
constexpr int kMaxThreads = 1024;
constexpr int kMaxImageSide = 16384;

}  // namespace covariant
