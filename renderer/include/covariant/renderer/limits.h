#pragma once

#include <covariant/scenes/image_size.h>  // kMaxImageSide, kMaxImagePixels

namespace covariant {

// What the renderer accepts: Embree crashes when asked for 100,000 threads, and a pixel's sums
// stay exact up to 65,536 samples.
constexpr int kMaxSamplesPerPixel = 65536;
// Antialiased by default, for the library and `covariant render` alike; AOVs stay point-sampled.
constexpr int kDefaultSamplesPerPixel = 16;
constexpr int kMaxThreads = 1024;
// Bounces of a path after the camera's hit (0: direct light alone): Cycles' default of 12, so that
// a scene renders alike in both; a path that long carries next to nothing (Russian roulette ends
// it), and beyond kMaxBounces a setting is a typo.
constexpr int kDefaultMaxBounces = 12;
constexpr int kMaxBounces = 1024;

}  // namespace covariant
