#pragma once

// Unidirectional path tracing (docs/design.md, "Path tracing"). The camera's hit is shaded as the
// direct integrator shades it; from there each variant traces its own path: it draws the
// continuation in its own space (ShadingVariant::sampleBounce), the world ray is traced, and the
// next vertex is shaded by the same variant with next-event estimation (shade()). A continuation
// ray carries indirect light only: the emitters and the environment it reaches were counted by
// next-event estimation at the vertex it left. Every number comes from the pixel's Sobol sequence
// at the vertex's depth (sobol_sampler.h), so a path does not depend on threads, tiles or ranks.

#include <covariant/renderer/embree_scene.h>
#include <covariant/renderer/render_settings.h>
#include <covariant/renderer/shading_variant.h>

#include "light_sampler.h"
#include "shadow_rays.h"

#include <cstdint>
#include <glm/glm.hpp>
#include <limits>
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

  // The light the path of `variant` from the camera's hit `point` (facing the viewer, with its
  // unit world geometric normal `ng` on the shaded side) brings back from its bounces: the
  // indirect light of the pixel sample `index` of the pixel whose sequence is `sequence`, whose
  // key is `key`. `record` (null: none) gets the path's bounces.
  glm::vec3 indirect(const ShadingVariant& variant, const SurfacePoint& point, const Normal3f& ng,
                     std::uint64_t key, std::uint64_t sequence, std::uint32_t index,
                     PathRecord* record = nullptr);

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
  // Traces the continuation `b` from `at` and moves `at` to the vertex it finds; false where it
  // finds none (the path then ends).
  bool advance(const BounceSample& b, std::uint64_t key, int depth, Vertex& at);

  const TraceJob& job_;
  std::vector<signed char> cache_;
  std::uint64_t shadow_ = 0, bounce_ = 0;
  ShadowRays visibility_;
};

}  // namespace covariant
