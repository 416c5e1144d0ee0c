#include <covariant/renderer/renderer.h>

#include <covariant/renderer/camera.h>
#include <covariant/renderer/memory_budget.h>
#include <covariant/renderer/render_cancelled.h>
#include <covariant/renderer/setting_error.h>
#include <covariant/util/format_bytes.h>
#include <covariant/util/input_error.h>

#include "coverage_filter.h"
#include "path_forks.h"
#include "round_trace.h"
#include "tile_loop.h"
#include "tile_tracer.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <algorithm>
#include <chrono>
#include <cmath>

namespace covariant {

struct Renderer::Traced {
  Scene flattenedScene;  // owned only in flattened mode
  const Scene* scene = nullptr;
  std::unique_ptr<EmbreeScene> embree;
  const std::vector<InstanceTransforms>* transforms = nullptr;  // the Embree scene's records
};

TileGrid::Rect TileGrid::rect(int index) const {
  const int x0 = (index % columns()) * tile, y0 = (index / columns()) * tile;
  return {x0, y0, std::min(x0 + tile, width), std::min(y0 + tile, height)};
}

Renderer::Renderer(const Scene& scene, RenderSettings settings)
    : scene_(scene), settings_(std::move(settings)) {
  prepare();
}

Renderer::Renderer(Scene&& scene, RenderSettings settings)
    : owned_(std::make_unique<const Scene>(std::move(scene))),
      scene_(*owned_),
      settings_(std::move(settings)) {
  prepare();
}

void Renderer::prepare() {
  checkRenderSettings(settings_);
  const Scene& scene = scene_;
  width_ = settings_.width > 0 ? settings_.width : scene.camera.width;
  height_ = settings_.height > 0 ? settings_.height : scene.camera.height;
  // A Scene built in code is not checked by a loader.
  const std::string sizeProblem = imageSizeProblem(width_, height_);
  if (!sizeProblem.empty())
    throw InputError(scene.path.empty() ? std::string("scene") : scene.path,
                     "the camera's resolution: " + sizeProblem);
  // Checked before any per-instance allocation: too large a scene is exit 3, not the OOM killer.
  requireMemory(estimateTracedSceneBytes(scene, false),
                (scene.path.empty() ? std::string("scene") : scene.path) +
                    ": the Embree scene of " + formatCount(scene.instances.size(), "instance"));
  device_ = std::make_unique<EmbreeDevice>(settings_.threads);
  device_->setMemoryLimit(
      static_cast<std::int64_t>(std::min<std::uint64_t>(availableMemoryBytes(), INT64_MAX)));
  stats_.width = width_;
  stats_.height = height_;
  stats_.spp = settings_.spp;
  stats_.inRounds = samplesInRounds(settings_);
  stats_.instances = scene.instances.size();
  stats_.prototypes = scene.prototypes.size();
  stats_.trianglesUnique = scene.trianglesUnique();
  stats_.trianglesInstanced = scene.trianglesInstanced();
}

Renderer::~Renderer() = default;

Renderer::Traced& Renderer::traced(bool flattened) {
  std::unique_ptr<Traced>& slot = flattened ? flattened_ : instanced_;
  if (slot) return *slot;
  auto t = std::make_unique<Traced>();
  if (flattened) {
    requireMemory(estimateTracedSceneBytes(scene_, true),
                  (scene_.path.empty() ? std::string("scene") : scene_.path) +
                      ": the flattened scene (" + std::to_string(scene_.trianglesInstanced()) +
                      " triangles)");
    t->flattenedScene = flattenScene(scene_);
    t->scene = &t->flattenedScene;
  } else {
    t->scene = &scene_;
  }
  tbb::task_arena arena = arenaOf(settings_.threads);
  arena.execute([&] {
    t->embree = std::make_unique<EmbreeScene>(
        *device_, *t->scene,
        flattened ? EmbreeScene::Mode::kFlattened : EmbreeScene::Mode::kInstanced,
        settings_.instancePath);
  });
  t->transforms = &t->embree->records();
  stats_.buildSeconds += t->embree->buildSeconds();
  stats_.embreeBytes += t->embree->embreeBytes();
  slot = std::move(t);
  return *slot;
}

namespace {

// validate's comparison of paths, where it asked for one (TraceHitRecords::paths) and paths are
// traced.
std::optional<PathForkTally> makePathForkTally(
    TraceHitRecords* records, const std::vector<const ShadingVariantInfo*>& variants,
    const RenderSettings& settings, int width, int height) {
  if (!records || !records->paths.reference || settings.integrator != Integrator::kPath)
    return std::nullopt;
  requireMemory(pathForkBytes(width, height, settings.spp, settings.maxBounces),
                "the reference's paths of every sample");
  return std::make_optional<PathForkTally>(records->paths, variants, width, height, settings.spp,
                                           settings.maxBounces);
}

}  // namespace

std::vector<Image> Renderer::render(const std::vector<const ShadingVariantInfo*>& variants,
                                    TraceHitRecords* records) {
  std::vector<std::string> channels = {"R", "G", "B", "A"};
  for (std::string& name : aovChannelNames(settings_.aovs)) channels.push_back(std::move(name));
  requireMemory(estimateImageBytes(width_, height_, channels.size(), variants.size()),
                formatCount(variants.size(), "image") + " of " + std::to_string(width_) + "x" +
                    std::to_string(height_) + " pixels and " +
                    formatCount(channels.size(), "channel"));
  // Each image made in place: copies of one would write every pixel twice per render.
  std::vector<Image> images;
  images.reserve(variants.size());
  for (std::size_t v = 0; v < variants.size(); ++v) {
    images.emplace_back(width_, height_, channels);
    images.back().opaqueBackground = scene_.background.has_value() || environmentOf(scene_);
  }

  if (samplesInRounds(settings_) && records)
    throw SettingError("noiseThreshold",
                       "hit records need the same samples in every pixel: no noise threshold or "
                       "time limit with them");
  double renderSeconds = 0.0;
  const int groups = (std::any_of(variants.begin(), variants.end(),
                                  [](auto* v) { return !v->tracesFlattenedScene; })
                          ? 1
                          : 0) +
                     (std::any_of(variants.begin(), variants.end(),
                                  [](auto* v) { return v->tracesFlattenedScene; })
                          ? 1
                          : 0);
  int group = 0;
  std::optional<PathForkTally> tally =
      makePathForkTally(records, variants, settings_, width_, height_);
  for (bool flattened : {false, true}) {
    std::vector<const ShadingVariantInfo*> selected;
    std::vector<Image*> targets;
    TracePaths paths{tally ? &*tally : nullptr, {}};
    for (std::size_t v = 0; v < variants.size(); ++v)
      if (variants[v]->tracesFlattenedScene == flattened) {
        selected.push_back(variants[v]);
        targets.push_back(&images[v]);
        paths.variants.push_back(v);
      }
    if (selected.empty()) continue;
    Traced& t = traced(flattened);
    HitRecords* hits = records ? &records->of(flattened) : nullptr;
    if (hits) {
      requireMemory(estimateHitRecordBytes(width_, height_, t.scene->lights.size()),
                    "the hit records of every pixel");
      *hits = HitRecords(width_, height_, settings_.spp, t.scene->lights.size());
    }
    const auto traceStart = std::chrono::steady_clock::now();
    trace(t, selected, targets, hits, tally ? &paths : nullptr, double(group) / groups,
          1.0 / groups);
    renderSeconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - traceStart).count();
    ++group;
  }
  stats_.renderSeconds += renderSeconds;
  if (tally) tally->finish();
  return images;
}

namespace {

// The tiles `schedule` hands this process: each worker pulls tiles until it has none left.
template <typename RenderTile, typename IsCancelled>
void renderScheduledTiles(TileSchedule& schedule, const TilePass& pass, int threads,
                          RenderTile& renderTile, IsCancelled& isCancelled) {
  schedule.beginPass(pass);
  struct EndPass {  // also when a worker throws: the schedule must let go of the images
    TileSchedule& schedule;
    ~EndPass() { schedule.endPass(); }
  } endPass{schedule};
  tbb::task_arena arena = arenaOf(threads);
  arena.execute([&] {
    tbb::parallel_for(0, arena.max_concurrency(), [&](int) {
      for (int index = schedule.nextTile(); index >= 0 && !isCancelled();
           index = schedule.nextTile()) {
        if (!renderTile(index)) return;
        schedule.tileDone(index);
        pass.tileFinished();
      }
    });
  });
}

}  // namespace

void Renderer::trace(Traced& t, const std::vector<const ShadingVariantInfo*>& variants,
                     std::vector<Image*>& images, HitRecords* records, const TracePaths* paths,
                     double progressBase, double progressShare) {
  const PinholeCamera camera(scene_.camera, width_, height_);
  const glm::mat4 clipFromWorld(camera.clipFromView() * camera.viewFromWorld());
  ShadingContext context = makeShadingContext(*t.scene, *t.transforms, glm::vec3(camera.eye()),
                                              clipFromWorld, environment_);
  environment_ = context.environment;
  const AreaLights areaLights(*t.scene);  // nothing stored without emitters
  context.sampledLights = !areaLights.empty() || context.environment;
  std::vector<std::unique_ptr<ShadingVariant>> shaders;
  for (const ShadingVariantInfo* info : variants) shaders.push_back(info->create(context));
  const HitFilter filter = bothFilters(
      settings_.primaryFilter ? settings_.primaryFilter(*t.scene, *t.transforms) : HitFilter(),
      coverageFilter(*t.scene, *t.transforms, RayKind::kCamera));
  // BRDF-technique and bounce rays see what shadow rays see (alpha, both sides of a single-sided
  // surface), so that the two techniques of direct light agree on what occludes.
  const HitFilter shadowFilter = coverageFilter(*t.scene, *t.transforms, RayKind::kShadow);
  const TraceJob job{*t.scene,
                     *t.transforms,
                     *t.embree,
                     camera,
                     context,
                     shaders,
                     settings_,
                     filter ? &filter : nullptr,
                     shadowFilter ? &shadowFilter : nullptr,
                     context.sampledLights ? &areaLights : nullptr,  // and the environment
                     glm::vec3(scene_.background.value_or(glm::dvec3(0.0))),
                     scene_.background ? nullptr : context.environment.get(),
                     images,
                     records,
                     paths};

  const TileGrid grid{width_, height_, std::max(1, settings_.tileSize)};
  std::atomic<std::uint64_t> primaryTotal{0}, shadowTotal{0}, bounceTotal{0}, samplesTotal{0},
      pixelsTotal{0};
  std::atomic<int> tilesDone{0};
  std::atomic<bool> cancelled{false};
  auto tileFinished = [&] {
    const int done = ++tilesDone;
    if (settings_.progress) settings_.progress(progressBase + progressShare * done / grid.count());
  };
  // False when cancelled part-way: the tile is incomplete.
  auto renderTile = [&](int tileIndex) {
    TileTracer tracer(job);
    const TileGrid::Rect rect = grid.rect(tileIndex);
    const std::uint64_t pixels =
        std::uint64_t(rect.x1 - rect.x0) * std::uint64_t(rect.y1 - rect.y0);
    std::uint64_t samples = 0;
    const bool complete = samplesInRounds(settings_)
                              ? renderTileInRounds(job, rect, tracer, samples)
                              : tracer.render(rect);
    if (!complete) cancelled = true;
    primaryTotal += tracer.primaryRays();
    shadowTotal += tracer.shadowRays();
    bounceTotal += tracer.bounceRays();
    samplesTotal += samplesInRounds(settings_) ? samples : pixels * std::uint64_t(settings_.spp);
    pixelsTotal += pixels;
    return complete;
  };
  auto isCancelled = [&] {
    if (settings_.cancel && settings_.cancel->load()) cancelled = true;
    return cancelled.load();
  };

  if (TileSchedule* schedule = settings_.tiles) {
    // A trace without the paths' reference compares with the paths an earlier trace kept.
    const bool keepRanks =
        paths && std::none_of(paths->variants.begin(), paths->variants.end(),
                              [&](std::size_t v) { return paths->tally->isReference(v); });
    renderScheduledTiles(*schedule, TilePass{grid, images, tileFinished, records, keepRanks},
                         settings_.threads, renderTile, isCancelled);
  } else if (samplesInRounds(settings_)) {
    RoundCounts counts;
    traceInRounds(
        job, grid, counts,
        [&](double f) {
          if (settings_.progress) settings_.progress(progressBase + progressShare * f);
        },
        isCancelled);
    primaryTotal += counts.primary;
    shadowTotal += counts.shadow;
    bounceTotal += counts.bounce;
    samplesTotal += counts.samples;
    pixelsTotal += std::uint64_t(grid.width) * std::uint64_t(grid.height);
  } else {
    forEachTile(grid, settings_.threads, [&](int index) {
      if (isCancelled() || !renderTile(index)) return false;
      tileFinished();
      return true;
    });
  }
  if (isCancelled()) throw RenderCancelled();
  stats_.raysPrimary += primaryTotal;
  stats_.raysShadow += shadowTotal;
  stats_.raysBounce += bounceTotal;
  stats_.samplesTaken += samplesTotal;
  stats_.pixelsSampled += pixelsTotal;
}

}  // namespace covariant
