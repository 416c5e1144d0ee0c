#pragma once

// How a Renderer renders: image size, samples, threads, AOVs, the shading options, and the hooks
// a caller sets (progress, cancel flag, tile schedule of a distributed run).

#include <covariant/renderer/aov.h>
#include <covariant/renderer/embree_scene.h>
#include <covariant/renderer/instance_transforms.h>
#include <covariant/renderer/limits.h>
#include <covariant/renderer/tile_schedule.h>
#include <covariant/scenes/scene.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace covariant {

// Where adaptive sampling stands after a round: its pixels still taking samples and the error
// estimates (relative to the threshold, 1 = converged) of the pixels not yet converged.
struct NoiseProgress {
  int samples = 0;                 // samples each active pixel has taken
  std::uint64_t activePixels = 0;  // still taking samples
  std::uint64_t pixels = 0;        // in the image
  double worstError = 0.0;         // over the pixels not converged; 0: none left
  double medianError = 0.0;
};

constexpr double kMaxNoiseThreshold = 1.0;
// Which techniques light a surface point from sampled lights (emitting meshes): both, weighted by
// multiple importance sampling, or one alone (to compare them; each is unbiased by itself).
enum class LightTechniques { kMis, kLightOnly, kBrdfOnly };
// Direct light alone, or unidirectional path tracing with next-event estimation at every vertex
// (docs/design.md, "Path tracing").
enum class Integrator { kDirect, kPath };
constexpr Integrator kAllIntegrators[] = {Integrator::kDirect, Integrator::kPath};
std::string_view toString(Integrator integrator);  // "direct", "path"
std::optional<Integrator> parseIntegrator(std::string_view name);
std::vector<std::string> integratorNames();

struct RenderSettings {
  // 0 with height 0: the camera's resolution; else a size imageSizeProblem accepts.
  int width = 0;
  int height = 0;
  int spp = kDefaultSamplesPerPixel;  // 1..kMaxSamplesPerPixel; 1: the pixel centre
  int threads = 0;                    // 0: every core; at most kMaxThreads
  std::uint64_t seed = 0;
  unsigned aovs = 0;  // Aov flags
  // A surface seen from behind is shaded as if it faced the viewer, so it is lit only by lights on
  // the viewer's side (pbrt, Mitsuba, Cycles). False: one-sided, the back of a surface is shaded
  // with its outward normal, which shows wrongly oriented normals as dark. AOVs are never flipped.
  bool twoSided = true;
  // Shadow rays from triangles with vertex normals start on the smooth surface the normals
  // describe (Hanika 2021), which removes the stepped shadow terminator of coarse meshes. False:
  // they start on the flat triangle, as before (for comparisons).
  bool smoothShadowStart = true;
  LightTechniques lightTechniques = LightTechniques::kMis;
  Integrator integrator = Integrator::kDirect;
  int maxBounces = kDefaultMaxBounces;  // 0..kMaxBounces, for the path integrator
  int tileSize = 16;                    // 1..kMaxImageSide
  // Primary rays through Embree packets of 4x4 neighbouring pixels (rtcIntersect16), or one by
  // one. Packets win on coherent views and lose when instances are a few pixels wide (figures:
  // docs/design.md, "Benchmarks").
  bool packets = true;
  // Native Embree instances or instance arrays (embree_scene.h); kAuto picks by the count.
  InstancePath instancePath = InstancePath::kAuto;
  // Optional test on primary-ray hits (back-face culling); shadow rays never use it.
  std::function<HitFilter(const Scene& traced, const std::vector<InstanceTransforms>&)>
      primaryFilter;
  // Adaptive sampling (docs/design.md, "Adaptive sampling"): a pixel stops taking samples once it
  // and its 8 neighbours have an error estimate below `noiseThreshold` (Cycles' noise threshold,
  // on Cycles' scale); `spp` stays the cap. 0: off, every pixel takes `spp` samples.
  double noiseThreshold = 0.0;  // 0 or in (0, kMaxNoiseThreshold]
  int minSamples = 0;           // 0: Cycles' rule from the threshold; else 4..kMaxSamplesPerPixel
  // Seconds of tracing after which no more rounds of samples are started; 0: none. Which round
  // the time runs out in depends on the machine: the image is then not reproducible.
  double timeLimit = 0.0;
  std::function<void(double fractionDone)> progress;  // called from worker threads
  // After each round of an adaptive (or time-limited) render, from the calling thread.
  std::function<void(const NoiseProgress&)> noiseProgress;
  const std::atomic<bool>* cancel = nullptr;
  // Null: every tile is rendered here. Otherwise it decides which tiles this process renders.
  TileSchedule* tiles = nullptr;
};

// Throws SettingError unless every member is in range (the comments of RenderSettings); a width
// without a height (or the reverse) is an error, not a mix with the camera's resolution.
void checkRenderSettings(const RenderSettings& settings);

// Whether samples are taken in rounds over the whole image (noise threshold or time limit).
inline bool samplesInRounds(const RenderSettings& settings) {
  return settings.noiseThreshold > 0.0 || settings.timeLimit > 0.0;
}

}  // namespace covariant
