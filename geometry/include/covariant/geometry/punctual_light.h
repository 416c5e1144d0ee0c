#pragma once

// KHR_lights_punctual's falloffs, one function per equation: the inverse square law of point and
// spot lights, and the spot light's smooth angular attenuation between its inner and outer cone.
// Each takes numbers a shading space has already computed in its own norm.

#include <algorithm>
#include <cmath>

namespace covariant {

// The spot cone as the extension's implementation note writes it: the scale
// 1 / max(0.001, cos(inner) - cos(outer)) and offset -cos(outer) * scale, once per light.
struct SpotCone {
  double scale = 1.0;
  double offset = 0.0;
};

inline SpotCone spotCone(double innerConeAngle, double outerConeAngle) {
  const double scale = 1.0 / std::max(0.001, std::cos(innerConeAngle) - std::cos(outerConeAngle));
  return {scale, -std::cos(outerConeAngle) * scale};
}

// The angular attenuation: t = saturate(cos(axis, -l) * scale + offset), then t^2. 1 inside the
// inner cone, 0 outside the outer one, smooth between.
template <typename T>
T spotAttenuation(T cosAxis, T scale, T offset) {
  const T t = std::clamp(cosAxis * scale + offset, T(0), T(1));
  return t * t;
}

// The inverse square law: intensity I (candela) at distance d gives irradiance I / d^2 on a
// surface facing the light.
template <typename T>
T inverseSquareFalloff(T distanceSquared) {
  return T(1) / distanceSquared;
}

}  // namespace covariant
