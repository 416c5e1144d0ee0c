#pragma once

// Emitting meshes as area lights (docs/design.md, "Area lights"): every triangle instance whose
// material emits is a light, chosen by power (world area times the luminance of the emission
// factor) and sampled uniformly by world area. Only emitting instances are stored: a scene
// without them holds two empty vectors.

#include <covariant/geometry/piecewise_constant.h>
#include <covariant/scenes/scene.h>

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace covariant {

class AreaLights {
 public:
  // A point drawn on an emitter, world space.
  struct Point {
    std::uint32_t instance = 0;
    std::uint32_t primitive = 0;
    glm::vec2 barycentrics{0.f};  // (u, v) of the prototype's own triangle, for its textures
    glm::dvec3 position{0.0};
    glm::vec3 normal{0.f};  // unit, outward
    float areaPdf = 0.f;    // selection probability over world area
  };

  explicit AreaLights(const Scene& scene);

  bool empty() const { return emitters_.empty(); }
  // The triangle by u.x (by power, u.x rescaled within its bin for the triangle), the point by
  // u.yz (uniform by area).
  Point sample(double select, const glm::dvec2& u) const;
  // The world point and normal of (instance, primitive) at barycentrics (u, v), as sample()
  // returns them; the density is the light's at that point, 0 for an instance that emits nothing.
  Point at(std::uint32_t instance, std::uint32_t primitive, const glm::vec2& barycentrics) const;

 private:
  struct Emitter {
    std::uint32_t instance = 0;
    float areaPdf = 0.f;            // luminance / total power, the same on every triangle
    PiecewiseConstant1D triangles;  // by world area
  };
  const Emitter* find(std::uint32_t instance) const;
  Point point(const Emitter& emitter, std::uint32_t primitive, const glm::dvec2& b) const;

  const Scene& scene_;
  std::vector<Emitter> emitters_;  // by instance index
  PiecewiseConstant1D power_;      // over emitters_
};

}  // namespace covariant
