#pragma once

#include <covariant/renderer/embree_scene.h>
#include <covariant/renderer/hit_records.h>
#include <covariant/renderer/image.h>
#include <covariant/renderer/instance_transforms.h>
#include <covariant/renderer/shading_variant.h>
#include <covariant/renderer/tile_schedule.h>
#include <covariant/scenes/image_size.h>  // kMaxImageSide, kMaxImagePixels
#include <covariant/scenes/input_error.h>
#include <covariant/scenes/scene.h>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace covariant {

// Every rendered image starts with R, G, B and A: the mean over the pixel's samples of the shaded
// colour (the scene's background colour where a sample hits nothing, else 0) and the fraction of
// samples that hit a surface. With no background colour R, G, B are premultiplied by A.
constexpr int kColourChannels = 4;

// Extra output channels (--aov), after R, G, B, A, point-sampled at each pixel centre.
enum Aov : unsigned {
  kAovNormal = 1u << 0,           // N.X N.Y N.Z: world shading normal, unit
  kAovGeometricNormal = 1u << 1,  // Ng.X Ng.Y Ng.Z: world geometric normal, unit, outward
  kAovDepth = 1u << 2,            // Z: ray distance t
  kAovPosition = 1u << 3,         // P.X P.Y P.Z: world hit point
  kAovInstance = 1u << 4,         // instance: leaf instance index, -1 where nothing was hit
};
constexpr unsigned kAllAovs = (1u << 5) - 1;

// The AOV names in channel order: normal, geometric-normal, depth, position, instance.
std::vector<std::string> aovNames();

// Parses "normal, depth,..." (blanks around the names allowed; "all" is every AOV); throws
// InputError naming the bad entry and the nearest known name.
unsigned parseAovList(const std::string& list);
std::vector<std::string> aovChannelNames(unsigned aovs);
std::vector<std::string> aovNames(unsigned aovs);  // "normal", "depth" ..., in channel order

// Thrown when RenderSettings::cancel becomes true; the command exits without writing anything.
class RenderCancelled : public std::runtime_error {
 public:
  RenderCancelled() : std::runtime_error("render interrupted") {}
};

// What the renderer accepts: Embree crashes when asked for 100,000 threads, and a pixel's sums
// stay exact up to 65,536 samples.
constexpr int kMaxSamplesPerPixel = 65536;
// Antialiased by default, for the library and `covariant render` alike; AOVs stay point-sampled.
constexpr int kDefaultSamplesPerPixel = 16;
constexpr int kMaxThreads = 1024;

// Checked by the Renderer (checkRenderSettings): a value out of range is a SettingError naming
// the member.
struct RenderSettings {
  // 0 with height 0: the camera's resolution; else a size imageSizeProblem accepts.
  int width = 0;
  int height = 0;
  int spp = kDefaultSamplesPerPixel;  // 1..kMaxSamplesPerPixel; 1: the pixel centre
  int threads = 0;                    // 0: every core; at most kMaxThreads
  std::uint64_t seed = 0;
  unsigned aovs = 0;
  // A surface seen from behind is shaded as if it faced the viewer, so it is lit only by lights on
  // the viewer's side (pbrt, Mitsuba, Cycles). False: one-sided, the back of a surface is shaded
  // with its outward normal, which shows wrongly oriented normals as dark. AOVs are never flipped.
  bool twoSided = true;
  // Shadow rays from triangles with vertex normals start on the smooth surface the normals
  // describe (Hanika 2021), which removes the stepped shadow terminator of coarse meshes. False:
  // they start on the flat triangle, as before (for comparisons).
  bool smoothShadowStart = true;
  int tileSize = 16;  // 1..kMaxImageSide
  // Primary rays through Embree packets of 4x4 neighbouring pixels (rtcIntersect16), or one by
  // one. Packets win on coherent views and lose when instances are a few pixels wide (figures:
  // docs/design.md, "Benchmarks").
  bool packets = true;
  // Native Embree instances or instance arrays (embree_scene.h); kAuto picks by the count.
  InstancePath instancePath = InstancePath::kAuto;
  // Optional test on primary-ray hits (back-face culling); shadow rays never use it.
  std::function<HitFilter(const Scene& traced, const std::vector<InstanceTransforms>&)>
      primaryFilter;
  std::function<void(double fractionDone)> progress;  // called from worker threads
  const std::atomic<bool>* cancel = nullptr;
  // Null: every tile is rendered here. Otherwise it decides which tiles this process renders.
  TileSchedule* tiles = nullptr;
};

// One rank of a distributed run (docs/distributed.md).
struct RankStats {
  int tiles = 0;             // rendered by this rank
  int threads = 0;           // its worker threads
  double busySeconds = 0.0;  // thread time spent rendering tiles, summed over its threads
  std::uint64_t bytesSent = 0;
};

struct RenderStats {
  int width = 0, height = 0, spp = 0;
  std::uint64_t raysPrimary = 0;
  std::uint64_t raysShadow = 0;
  double buildSeconds = 0.0;
  double renderSeconds = 0.0;
  std::size_t instances = 0, prototypes = 0;
  std::size_t trianglesUnique = 0, trianglesInstanced = 0;
  std::int64_t embreeBytes = 0;
  std::vector<RankStats> ranks;  // empty unless distributed; rays above are then every rank's
  double mraysPerSecond() const {
    return renderSeconds > 0 ? double(raysPrimary + raysShadow) / renderSeconds / 1e6 : 0.0;
  }
  // Busy thread time over the thread time the ranks had while rank 0 rendered: 1 when no thread
  // ever waited for a tile or for the network.
  double parallelEfficiency() const;
};

// A RenderSettings member out of range. `setting()` is the member's name ("spp", "height"), so
// that a command can report it under its own option name; what() reads "RenderSettings::spp:
// ...".
class SettingError : public InputError {
 public:
  SettingError(std::string setting, const std::string& message)
      : InputError("RenderSettings::" + setting, message), setting_(std::move(setting)) {}
  const std::string& setting() const { return setting_; }

 private:
  std::string setting_;
};

// Throws SettingError unless every member is in range (the comments of RenderSettings); a width
// without a height (or the reverse) is an error, not a mix with the camera's resolution.
void checkRenderSettings(const RenderSettings& settings);

// Renders a Scene with Embree instances. One trace serves several shading variants: each image
// of render() comes from the same rays, samples and shadow tests; variants that trace the
// flattened (baked) scene get their own trace over the same samples.
class Renderer {
 public:
  // Keeps a reference: `scene` must outlive the renderer.
  Renderer(const Scene& scene, RenderSettings settings);
  // Takes the scene over, e.g. straight from loadAnyScene(path): the renderer keeps it.
  Renderer(Scene&& scene, RenderSettings settings);
  // A const temporary can be neither kept by reference nor moved from.
  Renderer(const Scene&& scene, RenderSettings settings) = delete;
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // With `records`, each trace made also records every sample's hit (hit_records.h); under a
  // TileSchedule the records travel with the tiles (TilePass::records).
  std::vector<Image> render(const std::vector<const ShadingVariantInfo*>& variants,
                            TraceHitRecords* records = nullptr);
  Image render(const ShadingVariantInfo& variant) { return std::move(render({&variant}).front()); }

  const RenderStats& stats() const { return stats_; }
  const Scene& scene() const { return scene_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Traced;  // an Embree scene with its Scene and per-instance transforms
  Traced& traced(bool flattened);
  void trace(Traced& traced, const std::vector<const ShadingVariantInfo*>& variants,
             std::vector<Image*>& images, HitRecords* records, double progressBase,
             double progressShare);

  void prepare();  // what both constructors do once the scene is in place

  std::unique_ptr<const Scene> owned_;  // set when constructed from a temporary
  const Scene& scene_;
  RenderSettings settings_;
  int width_ = 0, height_ = 0;
  std::unique_ptr<EmbreeDevice> device_;
  std::unique_ptr<Traced> instanced_, flattened_;
  RenderStats stats_;
};

// The stratified sample offsets of pixel (i, j): the centre for spp 1, otherwise one jittered
// point per cell of a ceil(sqrt(spp)) grid, from a generator seeded by (seed, pixel) alone so
// that the image does not depend on the thread count.
glm::dvec2 sampleOffset(std::uint64_t seed, int i, int j, int width, int sample, int spp);

}  // namespace covariant
