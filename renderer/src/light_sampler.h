#pragma once

// The world-space decisions of direct lighting from sampled lights (docs/design.md, "Area
// lights"): per surface point one light sample (an emitter point, chosen by power, uniform by
// area, with its shadow ray) and one BRDF sample (a direction from the material's lobes around
// the reference's shading normal, traced to the emitter it hits, or to the environment where it
// hits nothing; the environment's own light sample is tile_tracer.cpp's). Drawn from the pixel's
// Sobol sequence, so that they do not depend on threads or tiles; traced once, shared by every
// variant.

#include <covariant/renderer/embree_scene.h>
#include <covariant/renderer/render_settings.h>
#include <covariant/renderer/shading_variant.h>

#include "area_lights.h"

#include <cstdint>
#include <glm/glm.hpp>

namespace covariant {

// Where a surface point's rays start and what they draw from.
struct SampleOrigin {
  glm::vec3 start{0.f};        // the shadow rays' start (shadow_start.h)
  Normal3f ng;                 // unit world geometric normal on the shaded side (faceTheViewer)
  float epsilon = 0.f;         // the step off the surface
  std::uint64_t sequence = 0;  // the pixel's Sobol sequence
  std::uint32_t index = 0;     // the camera sample's index in it
  std::uint64_t key = 0;       // the sample's key (sample_hash.h), for the rays' keys
};

class LightSampler {
 public:
  // `filter` (null: none) decides what a BRDF ray hits and what occludes a light sample, the
  // same for both so that the two techniques agree on what occludes (coverage_filter.h).
  LightSampler(const EmbreeScene& embree, const ShadingContext& context, const AreaLights& lights,
               const HitFilter* filter, LightTechniques techniques)
      : embree_(embree),
        context_(context),
        lights_(lights),
        filter_(filter),
        techniques_(techniques) {}

  // The point's two samples; `rays` counts the rays traced. `brdf` (null: none): the BRDF
  // technique's sample from a ray the caller traced (continuationSample), taken instead of
  // drawing and tracing one.
  void draw(const SurfacePoint& point, const SampleOrigin& origin, EmitterSamples& out,
            std::uint64_t& rays, const EmitterSample* brdf = nullptr) const;

  // The BRDF technique's sample of a path's continuation from a vertex whose unit world
  // geometric normal on the shaded side is `lit`: the ray along the unit world `direction` found
  // `hit` (invalid: nothing, the environment). A path tracer's continuation is drawn from the
  // BRDF technique's density (space_bounce.h: the same lobes, pSpecular and pdfs as the light
  // loop's), so its ray is that technique's sample and needs no ray of its own.
  EmitterSample continuationSample(const Hit& hit, const glm::dvec3& direction,
                                   const Normal3f& lit) const;

  // `out` (a point's BRDF-technique sample) set to `given`, as the light techniques take it.
  void useBrdfSample(const EmitterSample& given, EmitterSample& out) const;

 private:
  void lightSample(const SampleOrigin& origin, const glm::dvec2& u, double select,
                   EmitterSample& out, std::uint64_t& rays) const;
  void brdfSample(const SurfacePoint& point, const SampleOrigin& origin, const glm::dvec2& u,
                  double lobe, EmitterSample& out, std::uint64_t& rays) const;
  glm::vec3 radianceAt(const AreaLights::Point& p) const;
  // A BRDF ray that hit nothing: the environment's radiance and density that way, if any.
  void missEnvironment(const Normal3f& lit, const glm::dvec3& direction, EmitterSample& out) const;
  // A BRDF ray that hit `hit`: the emitter's point there, if it is one.
  void hitEmitter(const Hit& hit, EmitterSample& out) const;

  const EmbreeScene& embree_;
  const ShadingContext& context_;
  const AreaLights& lights_;
  const HitFilter* filter_;
  const LightTechniques techniques_;
};

}  // namespace covariant
