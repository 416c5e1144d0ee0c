#pragma once

// The equirectangular (latitude-longitude) map of directions, one function per equation, with
// Blender Cycles' orientation carried into covariant's +y-up world (Blender's z-up (x, y, z) is
// covariant's (x, z, -y)): the image centre looks along +x, its left quarter along -z and its
// right quarter along +z (seen from inside, unmirrored), its top row is +y. With theta the
// angle from +y and phi = atan2(-z, x) the azimuth:
//   u = 1/2 - phi / (2 pi),  v = theta / pi,  u, v in [0, 1), texel (0, 0) the top left.

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>

namespace covariant {

// The unit direction at image coordinates (u, v): theta = pi v, phi = pi (1 - 2u),
// d = (sin theta cos phi, cos theta, -sin theta sin phi).
inline glm::dvec3 equirectangularDirection(glm::dvec2 uv) {
  const double theta = glm::pi<double>() * uv.y;
  const double phi = glm::pi<double>() * (1.0 - 2.0 * uv.x);
  const double s = std::sin(theta);
  return {s * std::cos(phi), std::cos(theta), -s * std::sin(phi)};
}

// The image coordinates of a direction (any length but zero), u wrapped into [0, 1) and v
// clamped to [0, 1].
inline glm::dvec2 equirectangularUv(const glm::dvec3& d) {
  const double phi = std::atan2(-d.z, d.x);
  const double theta = std::acos(glm::clamp(d.y / glm::length(d), -1.0, 1.0));
  double u = 0.5 - phi / glm::two_pi<double>();
  if (u >= 1.0) u -= 1.0;
  return {u, theta / glm::pi<double>()};
}

// The four texels and weights of the bilinear lookup at image coordinates (u, v) of a width x
// height image whose texel (x, y) has its centre at ((x + 1/2) / width, (y + 1/2) / height): u
// wraps around (the image's left and right edges meet), v clamps at the poles. The value there is
// mix(mix(f(x0, y0), f(x1, y0), fx), mix(f(x0, y1), f(x1, y1), fx), fy). NaN coordinates (a zero
// direction) give texel (0, 0).
struct BilinearTexels {
  int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  double fx = 0.0, fy = 0.0;
};

inline BilinearTexels equirectangularBilinear(glm::dvec2 uv, int width, int height) {
  const double s = uv.x * width - 0.5, t = uv.y * height - 0.5;
  if (!(s == s) || !(t == t)) return {};
  BilinearTexels b;
  const double x = std::floor(s);
  b.fx = s - x;
  b.x0 = static_cast<int>(x) % width;
  if (b.x0 < 0) b.x0 += width;
  b.x1 = b.x0 + 1 == width ? 0 : b.x0 + 1;
  const double y = glm::clamp(t, 0.0, double(height - 1));
  b.y0 = std::min(static_cast<int>(y), height - 1);
  b.fy = y - b.y0;
  b.y1 = std::min(b.y0 + 1, height - 1);
  return b;
}

// The mean of the bilinear interpolant over texel k's cell, [k, k + 1] in texel units, is
// 1/8 f(k - 1) + 3/4 f(k) + 1/8 f(k + 1) along each axis (f(-1) = f(0) where it clamps): the
// weights, for the neighbour before, the texel and the one after.
inline constexpr double kBilinearCellMean[3] = {0.125, 0.75, 0.125};

// The solid angle per unit image area, dw / (du dv) = 2 pi^2 sin(theta): a density p(u, v) on
// the image is p / (2 pi^2 sin theta) on the sphere.
inline double equirectangularSolidAnglePerArea(double sinTheta) {
  return 2.0 * glm::pi<double>() * glm::pi<double>() * sinTheta;
}

}  // namespace covariant
