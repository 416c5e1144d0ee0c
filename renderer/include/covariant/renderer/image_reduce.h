#pragma once

// Smaller copies of an image, `factor` times smaller on each side (rounded up), for pictures that
// are shown smaller than they were rendered.

#include <covariant/renderer/image.h>

namespace covariant {

// Every channel averaged over its factor x factor block (a box filter).
Image boxReduced(const Image& image, int factor);

}  // namespace covariant
