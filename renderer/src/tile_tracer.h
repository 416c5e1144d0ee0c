#pragma once

// One tile of a render: primary rays in blocks of neighbouring pixels (one Embree packet each, or
// one ray at a time), every sample shaded by every variant, then the pixels, AOVs and hit records
// written. What all tiles of a trace share is a TraceJob; a TileTracer holds one tile's scratch.

#include <covariant/renderer/camera.h>
#include <covariant/renderer/embree_scene.h>
#include <covariant/renderer/hit_records.h>
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/shading_variant.h>

#include "adaptive_sampling.h"
#include "path_forks.h"
#include "path_tracer.h"
#include "shadow_rays.h"
#include "surface_hit.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace covariant {

struct TraceJob {
  const Scene& scene;  // the traced one (instanced or flattened)
  const std::vector<InstanceTransforms>& transforms;
  const EmbreeScene& embree;
  const PinholeCamera& camera;
  const ShadingContext& context;
  const std::vector<std::unique_ptr<ShadingVariant>>& shaders;
  const RenderSettings& settings;  // spp, seed, aovs, packets, twoSided, cancel
  const HitFilter* filter;         // camera rays; null: none
  // Every other ray: shadow rays, the BRDF technique's rays towards emitters and a path's
  // continuation rays, which must agree on what occludes (renderer.cpp); null: none.
  const HitFilter* shadowFilter;
  const AreaLights* areaLights;  // null: the scene has no sampled lights
  glm::vec3 background;
  const EnvironmentLight* missEnvironment;  // what camera rays that miss see; null: background
  std::vector<Image*>& images;              // one per shader
  HitRecords* records;                      // null: not recorded
  const TracePaths* paths;                  // null: paths not compared (path_forks.h)
};

class TileTracer {
 public:
  explicit TileTracer(const TraceJob& job);

  // Renders the pixels of `rect`; false when cancelled part-way (the tile is incomplete).
  bool render(const TileGrid::Rect& rect);
  // Adds samples [begin, end) to the active pixels of `rect` in `film` (adaptive_sampling.h);
  // false when cancelled part-way.
  bool renderRound(const TileGrid::Rect& rect, AdaptiveFilm& film, int begin, int end);
  // Writes the pixels of `rect` from the sums in `film`, with their AOVs.
  void writeFilm(const TileGrid::Rect& rect, const AdaptiveFilm& film);
  std::uint64_t primaryRays() const { return primary_; }
  std::uint64_t shadowRays() const { return shadow_ + (paths_ ? paths_->shadowRays() : 0); }
  std::uint64_t bounceRays() const { return paths_ ? paths_->bounceRays() : 0; }

 private:
  static constexpr int kPacket = EmbreeScene::kPacketSize;
  // A block's shape: kColumns x kRows pixels, one packet (a square traces faster than a row).
  static constexpr int kColumns = 4, kRows = kPacket / kColumns;
  // Up to kPacket pixels traced together: a kColumns x kRows square, or its active pixels.
  struct Block {
    int n = 0;
    int is[kPacket], js[kPacket];
    int i(int k) const { return is[k]; }
    int j(int k) const { return js[k]; }
    void add(int i, int j) {
      is[n] = i;
      js[n++] = j;
    }
  };
  template <typename Visit>
  bool forEachBlock(const TileGrid::Rect& rect, Visit&& visit);
  std::uint64_t pixelIndex(int i, int j) const {
    return std::uint64_t(j) * std::uint64_t(job_.camera.width()) + std::uint64_t(i);
  }
  void renderBlock(const Block& block);
  void traceRays(const Ray* rays, Hit* hits, int n);
  void shadeSample(const Block& block, int s);
  void shadeHit(int k, int s, std::size_t sample, const PixelSample& pixel);
  // With the path integrator, variant v's light from the camera's hit `point` (lit: its unit
  // world geometric normal on the shaded side) for the sample `index` of the pixel's `sequence`,
  // whose key is `key`: its direct light and its path's.
  glm::vec3 shadePath(std::size_t v, const SurfacePoint& point, const Normal3f& lit,
                      std::uint64_t key, std::uint64_t sequence, std::uint32_t index);
  // Sample s's colour into variant v's sum for the block's pixel k, inline (called per variant
  // per sample), and into the tallies where they are kept.
  void add(std::size_t v, int k, int s, const glm::vec3& colour) {
    const std::size_t at = v * kPacket + std::size_t(k);
    sum_[at] += colour;
    if (tally_) tally(at, s, colour);
  }
  void tally(std::size_t at, int s, const glm::vec3& colour);
  void tallyPaths(const PixelSample& pixel, int s, const PathBounce& camera);
  void loadSums(const Block& block, const AdaptiveFilm& film, const int* index);
  void traceCentres(const Block& block, bool reuseSample);
  void writePixels(const Block& block);
  void writeVariance(int k, float* out, std::size_t v) const;

  const TraceJob& job_;
  std::uint64_t primary_ = 0, shadow_ = 0;
  std::vector<signed char> cache_;
  std::optional<LightSampler> sampler_;  // with sampled lights only
  ShadowRays shadows_;
  std::optional<PathTracer> paths_;      // with the path integrator only
  std::vector<PathRecord> pathRecords_;  // per variant, the sample's path, when compared
  std::vector<glm::vec3> sum_;           // per variant, per pixel of the block
  // The half buffer of adaptive sampling and the squares of the variance AOV, when kept.
  std::vector<glm::vec3> half_;
  std::vector<glm::dvec3> squares_;
  bool tally_;                            // half_ or squares_ kept
  int varianceChannel_, samplesChannel_;  // -1: not written
  int covered_[kPacket] = {};
  int samples_[kPacket] = {};  // taken by each pixel of the block
  // The block's hit records, every sample of each pixel, kept until its pixels are written.
  std::size_t litWords_;
  std::vector<SampleHit> sampleHits_;
  std::vector<std::uint64_t> sampleLit_;
  Ray rays_[kPacket], centreRays_[kPacket];
  glm::dvec2 offsets_[kPacket];             // of rays_ in their pixels
  std::uint64_t sampleKeys_[kPacket] = {};  // of rays_' samples (sample_hash.h)
  bool keyed_;                              // a filter draws from the rays' keys
  Hit hits_[kPacket], centreHits_[kPacket];
};

}  // namespace covariant
