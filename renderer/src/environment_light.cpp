#include <covariant/geometry/equirectangular.h>
#include <covariant/geometry/hemisphere.h>
#include <covariant/geometry/luminance.h>
#include <covariant/renderer/environment_light.h>

#include <algorithm>
#include <cmath>
#include <glm/gtc/constants.hpp>
#include <stdexcept>
#include <vector>

namespace covariant {

namespace {

// The mean over texel (x, y)'s cell of the bilinear interpolant of `values` (a width x height
// image, u wrapping, v clamping as the lookup does): its 3 x 3 neighbourhood weighted by
// kBilinearCellMean along each axis. Positive wherever the interpolant is anywhere in the cell.
double cellMean(const std::vector<double>& values, int width, int height, int x, int y) {
  double mean = 0.0;
  for (int j = -1; j <= 1; ++j) {
    const int row = std::clamp(y + j, 0, height - 1);
    for (int i = -1; i <= 1; ++i) {
      const int column = (x + i + width) % width;
      mean += kBilinearCellMean[j + 1] * kBilinearCellMean[i + 1] *
              values[std::size_t(row) * std::size_t(width) + std::size_t(column)];
    }
  }
  return mean;
}

// Each texel cell's share of the light: the mean luminance of the interpolated image over it
// (after the scale, which may tint it), so that the density is positive wherever the lookup is,
// times the solid angle it covers, 2 pi^2 sin(theta) / (W H) at its centre row; the constants
// are dropped, the scale's largest channel too, so that no float texel's weight overflows.
PiecewiseConstant2D luminanceDistribution(const EnvironmentImage& image, glm::dvec3 scale) {
  const double largest = std::max(scale.r, std::max(scale.g, scale.b));
  if (largest > 0.0) scale /= largest;
  std::vector<double> luminance(image.texels.size());
  for (std::size_t t = 0; t < luminance.size(); ++t)
    luminance[t] = relativeLuminance(glm::dvec3(image.texels[t]) * scale);
  std::vector<float> weights(image.texels.size());
  for (int y = 0; y < image.height; ++y) {
    const double sinTheta = std::sin(glm::pi<double>() * (y + 0.5) / image.height);
    for (int x = 0; x < image.width; ++x)
      weights[std::size_t(y) * std::size_t(image.width) + std::size_t(x)] =
          static_cast<float>(cellMean(luminance, image.width, image.height, x, y) * sinTheta);
  }
  return PiecewiseConstant2D(weights, std::size_t(image.width), std::size_t(image.height));
}

// sin(theta) of a unit direction, theta its angle from +y.
double sinFromUp(const glm::dvec3& unit) {
  return std::sqrt(std::max(0.0, 1.0 - unit.y * unit.y));
}

}  // namespace

EnvironmentLight::EnvironmentLight(const Light& light)
    : image_(light.image),
      scale_(light.color * light.intensity),
      cosRotation_(std::cos(light.rotation)),
      sinRotation_(std::sin(light.rotation)) {
  if (light.type != LightType::kEnvironment)
    throw std::invalid_argument("EnvironmentLight from a light that is not an environment");
  if (image_) distribution_ = luminanceDistribution(*image_, scale_);
}

// The rotation about +y by the light's angle (counter-clockwise seen from above: +x turns to
// -z), and its inverse.
glm::dvec3 EnvironmentLight::worldFromLocal(const glm::dvec3& d) const {
  return {cosRotation_ * d.x + sinRotation_ * d.z, d.y, -sinRotation_ * d.x + cosRotation_ * d.z};
}

glm::dvec3 EnvironmentLight::localFromWorld(const glm::dvec3& d) const {
  return {cosRotation_ * d.x - sinRotation_ * d.z, d.y, sinRotation_ * d.x + cosRotation_ * d.z};
}

namespace {

// Texel index of coordinate t in [0, 1] over n texels; NaN (a zero direction) gives 0.
int texelIndex(double t, int n) {
  const double x = t * n;
  return x >= 0.0 ? std::min(static_cast<int>(std::min(x, double(n))), n - 1) : 0;
}

}  // namespace

// The texel a local direction falls in, the one its pdf is from.
glm::ivec2 EnvironmentLight::texelOf(const glm::dvec3& local) const {
  const glm::dvec2 uv = equirectangularUv(local);
  return {texelIndex(uv.x, image_->width), texelIndex(uv.y, image_->height)};
}

EnvironmentLight::Sample EnvironmentLight::sample(glm::dvec2 u, const glm::dvec3& normal) const {
  Sample s;
  if (!image_) {
    s.direction = cosineHemisphereDirection(u, normal);
    s.radiance = scale_;
    s.pdf = cosineHemispherePdf(normal, s.direction);
    return s;
  }
  const PiecewiseConstant2D::Sample p = distribution_.sample(u);
  const glm::dvec3 local = equirectangularDirection(p.point);
  const double sinTheta = sinFromUp(local);
  if (!(p.pdf > 0.0) || !(sinTheta > 0.0)) return s;
  s.direction = worldFromLocal(local);
  s.radiance = radiance(s.direction);
  s.pdf = p.pdf / equirectangularSolidAnglePerArea(sinTheta);
  return s;
}

double EnvironmentLight::pdf(const glm::dvec3& direction, const glm::dvec3& normal) const {
  if (!image_) return cosineHemispherePdf(normal, glm::normalize(direction));
  const glm::dvec3 local = localFromWorld(glm::normalize(direction));
  const double sinTheta = sinFromUp(local);
  if (!(sinTheta > 0.0)) return 0.0;
  const glm::ivec2 texel = texelOf(local);
  // The density of the texel's cell, looked up at its centre so that it is the cell's exactly.
  const glm::dvec2 centre((texel.x + 0.5) / image_->width, (texel.y + 0.5) / image_->height);
  return distribution_.pdf(centre) / equirectangularSolidAnglePerArea(sinTheta);
}

glm::dvec3 EnvironmentLight::radiance(const glm::dvec3& direction) const {
  if (!image_) return scale_;
  const BilinearTexels b = equirectangularBilinear(equirectangularUv(localFromWorld(direction)),
                                                   image_->width, image_->height);
  const auto at = [&](int x, int y) { return glm::dvec3(image_->at(x, y)); };
  return glm::mix(glm::mix(at(b.x0, b.y0), at(b.x1, b.y0), b.fx),
                  glm::mix(at(b.x0, b.y1), at(b.x1, b.y1), b.fx), b.fy) *
         scale_;
}

std::uint64_t EnvironmentLight::memoryBytes() const {
  if (!image_) return 0;
  const std::uint64_t texels = image_->texels.size(), rows = std::uint64_t(image_->height);
  return texels * (sizeof(float) + sizeof(double)) + rows * (sizeof(float) + sizeof(double)) +
         rows * sizeof(PiecewiseConstant1D);
}

}  // namespace covariant
