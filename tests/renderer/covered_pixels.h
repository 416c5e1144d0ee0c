#pragma once

// The mean of one channel over the pixels every sample of which hit a surface (alpha 1), with
// its standard error from the pixels' spread (pixels draw independent samples), for the tests
// that compare a rendered surface with its analytic radiance.

#include <covariant/renderer/image.h>

#include <algorithm>
#include <cmath>

namespace covariant::test {

struct CoveredPixels {
  double mean = 0.0;
  double error = 0.0;  // 0 below two pixels
  int count = 0;
};

inline CoveredPixels coveredPixels(const Image& image, int c) {
  double sum = 0.0, squares = 0.0;
  int n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const float* px = image.at(x, y);
      if (px[3] != 1.f) continue;
      sum += double(px[c]);
      squares += double(px[c]) * double(px[c]);
      ++n;
    }
  if (n == 0) return {};
  const double mean = sum / n;
  const double error = n > 1 ? std::sqrt(std::max(0.0, squares / n - mean * mean) / (n - 1)) : 0.0;
  return {mean, error, n};
}

}  // namespace covariant::test
