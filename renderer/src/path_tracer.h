#pragma once

// Unidirectional path tracing (docs/design.md, "Path tracing"). The camera's hit is shaded as the
// direct integrator shades it; from there each variant traces its own path: it draws the
// continuation in its own space (ShadingVariant::sampleBounce), the world ray is traced, and the
// next vertex is shaded by the same variant with next-event estimation (shade()). From the first
// bounce on, the continuation drawn at a vertex is also its BRDF technique's sample for multiple
// importance sampling (its density is that technique's: the same lobes, pSpecular and pdfs,
// space_bounce.h), so it is traced once, before the vertex is shaded, and the emitter or the
// environment it reaches is weighted there against their light samples; past that it carries
// indirect light only. Every number comes from the pixel's Sobol sequence
// at the vertex's depth (sobol_sampler.h), so a path does not depend on threads, tiles or ranks.

#include <covariant/renderer/embree_scene.h>
#include <covariant/renderer/render_settings.h>
#include <covariant/renderer/shading_variant.h>

#include "light_sampler.h"
#include "shadow_rays.h"

#include <cstdint>
#include <glm/glm.hpp>
#include <limits>
#include <optional>
#include <vector>

namespace covariant {

struct TraceJob;  // tile_tracer.h

// One bounce of a path as validate compares paths between variants.
struct PathBounce {
  double margin = std::numeric_limits<double>::infinity();  // the BounceSample's
  // The lights that lit the vertex (recordSample's set, and which emitter samples arrived), as a
  // hash: the same vertex lit otherwise is a shadow edge decided by rounding, a tie.
  std::uint64_t lit = 0;
  std::uint32_t instance = 0, primitive = 0;  // the vertex it found, unless ended
  // The unit world direction of the continuation ray (BounceSample::direction; zero without a
  // lobe): two rays a rounding apart that found other vertices at a boundary are a tie.
  glm::vec3 direction{0.f};
  bool ended = false;  // the path ended at this bounce: no lobe, roulette, a miss
  // The vertex was found at a grazing angle (kGrazingCosine) or within kEdgeBarycentric of its
  // triangle's edge, where rounding of the direction decides which surface or triangle it is.
  bool grazing = false;
};

// The bounces of one variant's path from one camera sample, first bounce first.
struct PathRecord {
  std::vector<PathBounce> bounces;
};

// The numbers of the bounce from the vertex at `depth` of sample `index`.
BounceRandom bounceRandom(std::uint64_t sequence, std::uint32_t index, int depth);

// The key the rays of the vertex at `depth` draw their keys from (sample_hash.h): the sample's
// own for the camera's hit.
std::uint64_t vertexKey(std::uint64_t sample, int depth);

// The environment's direction for a vertex at `depth` of sample `index`, from its own Sobol
// pair, for the side of the surface whose unit world normal is `lit`, and its radiance over pi
// pdf: the Monte Carlo weight in the unit the light loop shades with. None without environment.
EnvironmentSample environmentSample(const EnvironmentLight* environment, LightTechniques techniques,
                                    std::uint64_t sequence, std::uint32_t index, int depth,
                                    const glm::vec3& lit);

// Russian roulette as pbrt-v4's: from bounce kRouletteStart on, a path whose throughput's
// largest component m is below 1 goes on with probability m and is divided by it; false: ends.
constexpr int kRouletteStart = 3;
bool survivesRoulette(glm::vec3& throughput, int bounce, double u);

class PathTracer {
 public:
  // `sampler`: the tile's light sampler, null without sampled lights.
  PathTracer(const TraceJob& job, const LightSampler* sampler);

  // The continuation drawn from a vertex: the variant's sample, the path's throughput past it
  // (roulette's division included), whether the path goes on, and whether its ray was traced
  // (`ray`, which found `hit`, invalid where nothing).
  struct Continuation {
    BounceSample bounce;
    glm::vec3 throughput{0.f};
    bool continues = false, traced = false;
    Ray ray;
    Hit hit;
  };

  // The continuation of `variant`'s path from the camera's hit `point` (facing the viewer, with
  // its unit world geometric normal `ng` on the shaded side), for the pixel sample `index` of the
  // pixel whose sequence is `sequence`, whose key is `key`; none without bounces.
  std::optional<Continuation> fromCamera(const ShadingVariant& variant, const SurfacePoint& point,
                                         const Normal3f& ng, std::uint64_t key,
                                         std::uint64_t sequence, std::uint32_t index);

  // Gives `visibility` continuation `c`, from a vertex lit on the side of its unit world normal
  // `lit`, as that vertex's BRDF-technique sample, where continuations are that sample (there
  // are sampled lights and the BRDF technique is one of the light techniques).
  void giveBrdfSample(const Continuation& c, const Normal3f& lit, ShadowRays& visibility) const;

  // The light the path of `variant` from the camera's hit `point`, whose continuation is
  // `first` (fromCamera), brings back from its bounces: the pixel sample's indirect light.
  // `record` (null: none) gets the path's bounces.
  glm::vec3 indirect(const ShadingVariant& variant, const SurfacePoint& point, const Normal3f& ng,
                     Continuation first, std::uint64_t key, std::uint64_t sequence,
                     std::uint32_t index, PathRecord* record = nullptr);

  std::uint64_t shadowRays() const { return shadow_; }
  std::uint64_t bounceRays() const { return bounce_; }

 private:
  // A vertex of the path: its point (facing the viewer), its hit, its unit world geometric
  // normal and whether two-sided shading turned it round (-1).
  struct Vertex {
    SurfacePoint point;
    Hit hit;
    Normal3f ngWorld;
    float facing = 1.f;
    Normal3f lit() const { return ngWorld * facing; }  // on the shaded side
  };
  // The continuation from `at`, the vertex at `depth`, reached with `throughput`, traced where
  // the path goes on or it is the vertex's BRDF-technique sample.
  Continuation leave(const ShadingVariant& variant, const Vertex& at, std::uint64_t key,
                     std::uint64_t sequence, std::uint32_t index, int depth,
                     const glm::vec3& throughput);
  // Moves `at` to the vertex at `depth` that `ray` found at `hit`.
  void moveTo(const Ray& ray, const Hit& hit, int depth, Vertex& at) const;

  const TraceJob& job_;
  std::vector<signed char> cache_;
  std::uint64_t shadow_ = 0, bounce_ = 0;
  ShadowRays visibility_;
  const LightSampler* sampler_;
  // Whether the vertices' BRDF-technique samples are their continuations (step): where there
  // are sampled lights and the BRDF technique is one of the light techniques.
  const bool brdfFromContinuation_;
};

}  // namespace covariant
