#include "perturbed_variant.h"

#include <cmath>
#include <cstring>
#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>

#include "sample_hash.h"

namespace covariant {

namespace {

std::uint64_t bitsOf(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}

// The bounce's random numbers are a function of (seed, pixel, sample, depth) alone
// (sobol_sampler.h), so their bits key the perturbation as the ray's key would.
double turnOf(const BounceRandom& u, std::uint64_t stream) {
  std::uint64_t key = splitmix64(stream);
  for (double x : {u.direction.x, u.direction.y, u.lobe, u.survive})
    key = splitmix64(key ^ bitsOf(x));
  return unitFromBits(key);
}

class PerturbedVariant : public ShadingVariant {
 public:
  PerturbedVariant(std::unique_ptr<ShadingVariant> inner, double angle, std::uint64_t stream)
      : inner_(std::move(inner)), angle_(angle), stream_(stream) {}
  glm::vec3 shade(const SurfacePoint& point, LightVisibility& visibility) const override {
    return inner_->shade(point, visibility);
  }
  BounceSample sampleBounce(const SurfacePoint& point, const BounceRandom& u) const override {
    BounceSample sample = inner_->sampleBounce(point, u);
    if (sample.present)
      sample.direction = rotatedDirection(sample.direction, angle_, turnOf(u, stream_));
    return sample;
  }

 private:
  std::unique_ptr<ShadingVariant> inner_;
  double angle_;
  std::uint64_t stream_;
};

}  // namespace

glm::dvec3 rotatedDirection(const glm::dvec3& direction, double angle, double turn) {
  // A perpendicular from the axis the direction is least along, then turned about it.
  const glm::dvec3 a = glm::abs(direction);
  const glm::dvec3 axis = a.x <= a.y && a.x <= a.z ? glm::dvec3(1, 0, 0)
                          : a.y <= a.z             ? glm::dvec3(0, 1, 0)
                                                   : glm::dvec3(0, 0, 1);
  const glm::dvec3 p = glm::normalize(glm::cross(direction, axis));
  const glm::dvec3 q = glm::cross(direction, p);
  const double phi = glm::two_pi<double>() * turn;
  const glm::dvec3 towards = std::cos(phi) * p + std::sin(phi) * q;
  return glm::normalize(std::cos(angle) * direction + std::sin(angle) * towards);
}

ShadingVariantInfo perturbedVariantInfo(const ShadingVariantInfo& inner, double angle,
                                        std::uint64_t stream) {
  ShadingVariantInfo info = inner;
  info.name = inner.name + "~" + std::to_string(stream);
  info.description = inner.description + ", every bounce direction turned by a rounding";
  const auto create = inner.create;
  info.create = [create, angle, stream](const ShadingContext& context) {
    return std::unique_ptr<ShadingVariant>(
        std::make_unique<PerturbedVariant>(create(context), angle, stream));
  };
  return info;
}

}  // namespace covariant
