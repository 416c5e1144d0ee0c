#pragma once

// The one limit on image sizes, shared by the scene file's `resolution`, a glTF camera, the
// `--resolution` option and RenderSettings: each side at most 16384 pixels, and at most 2^26
// pixels in all (256 MiB per float channel), so that a typo costs an error rather than minutes
// and gigabytes.

#include <string>

namespace covariant {

constexpr int kMaxImageSide = 16384;
constexpr long long kMaxImagePixels = 1LL << 26;

// Empty when width x height is an image size the renderer accepts, else what is wrong without
// the place: "each side must be between 1 and 16384, got 0x480", "16384x16384 is 268435456
// pixels, more than 2^26 (67108864)".
std::string imageSizeProblem(long long width, long long height);

}  // namespace covariant
