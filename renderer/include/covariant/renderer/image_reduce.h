#pragma once

// Smaller copies of an image, `factor` times smaller on each side (rounded up), for pictures that
// are shown smaller than they were rendered, and zoomed-in parts of one.

#include <covariant/renderer/image.h>

namespace covariant {

// Every channel averaged over its factor x factor block (a box filter).
Image boxReduced(const Image& image, int factor);

// The pixels [x, x + width) x [y, y + height) of `image` (inside it), each shown as a zoom x zoom
// block (nearest neighbour: every pixel stays visible as itself).
Image zoomedRegion(const Image& image, int x, int y, int width, int height, int zoom);

}  // namespace covariant
