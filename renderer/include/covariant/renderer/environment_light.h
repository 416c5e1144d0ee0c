#pragma once

// An environment light: radiance arriving from every direction at infinity, an equirectangular
// image (geometry/equirectangular.h, interpolated bilinearly between texel centres, as Cycles'
// Linear interpolation does) turned about +y and scaled by colour x intensity, or that scale
// alone (uniform). Built once per Renderer from the scene's light and shared by its traces.
// Image environments are importance-sampled by luminance: texel cell (x, y) is drawn with
// probability proportional to the mean luminance of the interpolated image over it (which is
// positive wherever the lookup is) times sin(theta) at its centre (the solid angle it covers),
// then a point uniform in it, so that a sample's solid-angle pdf is p(u, v) / (2 pi^2 sin theta).
// Uniform environments are sampled cosine-weighted about the normal of the side being lit, pdf
// max(0, cos) / pi (a Lambertian surface that nothing hides then gets no noise at all; image
// environments do not use the normal). pdf() is the density sample() draws with and radiance()
// the lookup a sample carries, so that a direction found by any other strategy (a BRDF sample) is
// weighted consistently.

#include <covariant/geometry/piecewise_constant.h>
#include <covariant/scenes/scene.h>

#include <cstdint>
#include <glm/glm.hpp>
#include <memory>

namespace covariant {

class EnvironmentLight {
 public:
  struct Sample {
    glm::dvec3 direction{0.0, 1.0, 0.0};  // world, unit: the way towards the environment
    glm::dvec3 radiance{0.0};             // arriving from there
    double pdf = 0.0;                     // per steradian; 0: nothing to sample (a black image)
  };

  // `light` must be of type kEnvironment (else std::invalid_argument).
  explicit EnvironmentLight(const Light& light);

  // One direction drawn from the two uniform numbers in [0, 1)^2 for a surface point whose lit
  // side has the unit world normal `normal`.
  Sample sample(glm::dvec2 u, const glm::dvec3& normal) const;
  // The solid-angle density sample() draws `direction` (any non-zero length) with there.
  double pdf(const glm::dvec3& direction, const glm::dvec3& normal) const;
  // The radiance arriving from `direction` (any non-zero length).
  glm::dvec3 radiance(const glm::dvec3& direction) const;

  bool uniform() const { return !image_; }
  // What the sampling distribution holds (the image is the scene's).
  std::uint64_t memoryBytes() const;

 private:
  glm::dvec3 localFromWorld(const glm::dvec3& d) const;
  glm::dvec3 worldFromLocal(const glm::dvec3& d) const;
  glm::ivec2 texelOf(const glm::dvec3& local) const;

  std::shared_ptr<const EnvironmentImage> image_;  // null: uniform
  glm::dvec3 scale_{1.0};                          // colour x intensity
  double cosRotation_ = 1.0, sinRotation_ = 0.0;   // about +y
  PiecewiseConstant2D distribution_;               // over the image, empty when uniform
};

}  // namespace covariant
