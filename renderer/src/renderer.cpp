#include <covariant/renderer/renderer.h>

#include <covariant/geometry/shading_math.h>

#include <covariant/renderer/camera.h>
#include <covariant/renderer/memory_budget.h>
#include <covariant/renderer/shadow_start.h>
#include <covariant/scenes/input_error.h>
#include <covariant/scenes/nearest_name.h>

#include "tile_loop.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace covariant {

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double unitFromBits(std::uint64_t bits) {
  return double(bits >> 11) * 0x1.0p-53;
}

struct AovName {
  const char* name;
  Aov bit;
};
constexpr AovName kAovNames[] = {{"normal", kAovNormal},
                                 {"geometric-normal", kAovGeometricNormal},
                                 {"depth", kAovDepth},
                                 {"position", kAovPosition},
                                 {"instance", kAovInstance}};

}  // namespace

std::vector<std::string> aovNames() {
  std::vector<std::string> names;
  for (const AovName& aov : kAovNames) names.push_back(aov.name);
  return names;
}

namespace {

unsigned parseAov(const std::string& name) {
  if (name == "all") return kAllAovs;
  for (const AovName& aov : kAovNames)
    if (name == aov.name) return aov.bit;
  std::vector<std::string> known = aovNames();
  known.push_back("all");
  throw InputError("", "unknown AOV '" + name + "' " + nameHint(name, known));
}

}  // namespace

unsigned parseAovList(const std::string& list) {
  unsigned aovs = 0;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto first = item.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    aovs |= parseAov(item.substr(first, item.find_last_not_of(" \t") + 1 - first));
  }
  return aovs;
}

std::vector<std::string> aovNames(unsigned aovs) {
  std::vector<std::string> names;
  for (const AovName& aov : kAovNames)
    if (aovs & aov.bit) names.push_back(aov.name);
  return names;
}

std::vector<std::string> aovChannelNames(unsigned aovs) {
  std::vector<std::string> names;
  if (aovs & kAovNormal) names.insert(names.end(), {"N.X", "N.Y", "N.Z"});
  if (aovs & kAovGeometricNormal) names.insert(names.end(), {"Ng.X", "Ng.Y", "Ng.Z"});
  if (aovs & kAovDepth) names.push_back("Z");
  if (aovs & kAovPosition) names.insert(names.end(), {"P.X", "P.Y", "P.Z"});
  if (aovs & kAovInstance) names.push_back("instance");
  return names;
}

glm::dvec2 sampleOffset(std::uint64_t seed, int i, int j, int width, int sample, int spp) {
  if (spp == 1) return {0.5, 0.5};
  const int nx = static_cast<int>(std::ceil(std::sqrt(double(spp))));
  const int ny = (spp + nx - 1) / nx;
  const std::uint64_t pixel = static_cast<std::uint64_t>(j) * static_cast<std::uint64_t>(width) + i;
  const std::uint64_t key = splitmix64(
      splitmix64(seed) ^ (pixel * 0x100000001B3ull + static_cast<std::uint64_t>(sample)));
  const double jx = unitFromBits(splitmix64(key));
  const double jy = unitFromBits(splitmix64(key ^ 0xD1B54A32D192ED03ull));
  return {((sample % nx) + jx) / nx, ((sample / nx) % ny + jy) / ny};
}

struct Renderer::Traced {
  Scene flattenedScene;  // owned only in flattened mode
  const Scene* scene = nullptr;
  std::vector<InstanceTransforms> flattenedTransforms;
  const std::vector<InstanceTransforms>* transforms = nullptr;
  std::unique_ptr<EmbreeScene> embree;
};

namespace {

// Shadow rays from one surface point, traced on first use and remembered for the other variants.
class ShadowRays final : public LightVisibility {
 public:
  ShadowRays(const EmbreeScene& scene, const ShadingContext& context,
             std::vector<signed char>& cache, std::uint64_t& counter, bool smoothStart)
      : scene_(scene),
        context_(context),
        cache_(cache),
        counter_(counter),
        smoothStart_(smoothStart) {}

  void reset(const SurfacePoint& point, const glm::vec2& uv, const glm::vec3& ngWorld,
             float facing) {
    point_ = &point;
    uv_ = uv;
    facing_ = facing;
    ng_ = ngWorld;
    const glm::vec3 a = glm::abs(point.pWorld);
    epsilon_ = 1e-4f * std::max(1.f, std::max(a.x, std::max(a.y, a.z)));
    started_ = false;
    std::fill(cache_.begin(), cache_.end(), static_cast<signed char>(-1));
  }

  bool visible(std::size_t k) override {
    if (cache_[k] >= 0) return cache_[k] != 0;
    const PreparedLight& light = context_.lights[k];
    bool result = true;
    if (light.shadows && light.type != LightType::kAmbient) {
      if (!started_) {  // only points that a light's shadow test reaches pay for the smooth start
        start_ = smoothStart_ ? smoothShadowStart(*context_.scene, *context_.transforms, *point_,
                                                  uv_, facing_)
                              : point_->pWorld;
        started_ = true;
      }
      Ray ray;
      ray.direction = light.toLight;
      if (light.type == LightType::kPoint) {
        const glm::vec3 d = light.position - start_;
        const float distance = glm::length(d);
        ray.direction = d / distance;
        ray.tfar = distance * (1.f - 1e-4f);
      }
      // Step off the surface on the light's side so the ray cannot hit its own triangle.
      const float side = glm::dot(ng_, ray.direction) >= 0.f ? 1.f : -1.f;
      ray.origin = start_ + ng_ * (side * epsilon_);
      ++counter_;
      result = !scene_.occluded(ray);
    }
    cache_[k] = result ? 1 : 0;
    return result;
  }

 private:
  const EmbreeScene& scene_;
  const ShadingContext& context_;
  std::vector<signed char>& cache_;
  std::uint64_t& counter_;
  const bool smoothStart_;
  const SurfacePoint* point_ = nullptr;
  glm::vec2 uv_{0.f};
  float facing_ = 1.f;
  glm::vec3 ng_{0.f}, start_{0.f};
  bool started_ = false;
  float epsilon_ = 1e-4f;
};

// A per-vertex attribute at the hit, by the hit's barycentrics.
template <typename T>
T interpolate(const std::vector<T>& values, const glm::uvec3& tri, const Hit& hit) {
  return (1.f - hit.u - hit.v) * values[tri.x] + hit.u * values[tri.y] + hit.v * values[tri.z];
}

// What the material's textures and the vertex colour make of its albedo and emission at the
// hit: computed once here, so that every shading variant gets the same albedo.
void applyColors(const TriangleMesh& mesh, const Material& material, const Hit& hit,
                 SurfacePoint& point) {
  const glm::uvec3 tri = mesh.triangles[hit.primitive];
  if (mesh.hasVertexColors()) point.color = interpolate(mesh.colors, tri, hit);
  auto uv = [&](const TextureSlot& slot) {
    return mesh.hasTexcoords(slot.texCoord) ? interpolate(mesh.texcoords[slot.texCoord], tri, hit)
                                            : glm::vec2(0.f);
  };
  if (material.albedoTexture.texture)
    point.color *= sampleTexture(material.albedoTexture, uv(material.albedoTexture));
  if (material.emissionTexture.texture)
    point.emissive = sampleTexture(material.emissionTexture, uv(material.emissionTexture));
}

SurfacePoint surfacePoint(const Scene& scene, const std::vector<InstanceTransforms>& transforms,
                          const Ray& ray, const Hit& hit) {
  SurfacePoint point;
  point.instance = hit.instance;
  point.primitive = hit.primitive;
  const InstanceTransforms& m = transforms[hit.instance];
  const Instance& instance = scene.instances[hit.instance];
  const Prototype& prototype = scene.prototypes[instance.prototype];
  point.pWorld = ray.origin + hit.t * ray.direction;
  point.pObject = objectFromWorldPoint(m.objectFromWorld, m.translation, point.pWorld);
  point.ngObject = hit.ngObject;
  point.nObject = hit.ngObject;
  if (prototype.kind != PrototypeKind::kTriangles) return point;
  const TriangleMesh& mesh = prototype.mesh;
  if (mesh.hasVertexNormals()) {
    const glm::vec3 n = interpolate(mesh.normals, mesh.triangles[hit.primitive], hit);
    if (glm::dot(n, n) > 0.f) point.nObject = n;
  }
  applyColors(mesh, scene.materials[instance.material], hit, point);
  return point;
}

// Two-sided shading: a hit on the back of a surface is shaded as the front of a surface facing
// the other way. Decided once here, from the world geometric normal, and passed to every variant
// as object-space normals of the opposite sign, which every normal map (linear) keeps opposite.
// Returns -1 where it turned the normals round, else 1.
float faceTheViewer(SurfacePoint& point, const glm::vec3& ngWorld, const glm::vec3& direction) {
  if (!(glm::dot(ngWorld, direction) > 0.f)) return 1.f;
  point.nObject = -point.nObject;
  point.ngObject = -point.ngObject;
  return -1.f;
}

// The AOV channels of one pixel, from its centre ray, into every image after R, G, B, A.
void writeAovs(const Scene& scene, const std::vector<InstanceTransforms>& transforms,
               const Ray& ray, const Hit& hit, unsigned aovs, std::vector<Image*>& images, int i,
               int j) {
  float values[16];
  float* aov = values;
  SurfacePoint point;
  glm::vec3 n(0.f), ng(0.f);
  if (hit.valid()) {
    point = surfacePoint(scene, transforms, ray, hit);
    const InstanceTransforms& m = transforms[hit.instance];
    n = normalWorldFromObject(m, point.nObject);
    ng = normalWorldFromObject(m, point.ngObject);
  }
  if (aovs & kAovNormal) aov = std::copy_n(&n.x, 3, aov);
  if (aovs & kAovGeometricNormal) aov = std::copy_n(&ng.x, 3, aov);
  if (aovs & kAovDepth) *aov++ = hit.valid() ? hit.t : std::numeric_limits<float>::infinity();
  if (aovs & kAovPosition) aov = std::copy_n(&point.pWorld.x, 3, aov);
  if (aovs & kAovInstance) *aov++ = hit.valid() ? float(hit.instance) : -1.f;
  for (Image* image : images) std::copy(values, aov, image->at(i, j) + kColourChannels);
}

}  // namespace

TileGrid::Rect TileGrid::rect(int index) const {
  const int x0 = (index % columns()) * tile, y0 = (index / columns()) * tile;
  return {x0, y0, std::min(x0 + tile, width), std::min(y0 + tile, height)};
}

double RenderStats::parallelEfficiency() const {
  double busy = 0.0, threads = 0.0;
  for (const RankStats& rank : ranks) {
    busy += rank.busySeconds;
    threads += rank.threads;
  }
  return threads > 0 && renderSeconds > 0 ? busy / (threads * renderSeconds) : 0.0;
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
  if (width_ <= 0 || height_ <= 0)
    throw InputError(scene.path.empty() ? std::string("scene") : scene.path,
                     "the camera's resolution must be positive");
  // Checked before any per-instance allocation: too large a scene is exit 3, not the OOM killer.
  requireMemory(estimateTracedSceneBytes(scene, false),
                (scene.path.empty() ? std::string("scene") : scene.path) +
                    ": the Embree scene of " + std::to_string(scene.instances.size()) +
                    " instances");
  device_ = std::make_unique<EmbreeDevice>(settings_.threads);
  device_->setMemoryLimit(
      static_cast<std::int64_t>(std::min<std::uint64_t>(availableMemoryBytes(), INT64_MAX)));
  transforms_ = makeInstanceTransforms(scene);
  stats_.width = width_;
  stats_.height = height_;
  stats_.spp = settings_.spp;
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
    t->flattenedTransforms = makeInstanceTransforms(t->flattenedScene);
    t->scene = &t->flattenedScene;
    t->transforms = &t->flattenedTransforms;
  } else {
    t->scene = &scene_;
    t->transforms = &transforms_;
  }
  tbb::task_arena arena = arenaOf(settings_.threads);
  arena.execute([&] {
    t->embree = std::make_unique<EmbreeScene>(
        *device_, *t->scene, *t->transforms,
        flattened ? EmbreeScene::Mode::kFlattened : EmbreeScene::Mode::kInstanced,
        settings_.instancePath);
  });
  stats_.buildSeconds += t->embree->buildSeconds();
  stats_.embreeBytes += t->embree->embreeBytes();
  slot = std::move(t);
  return *slot;
}

std::vector<Image> Renderer::render(const std::vector<const ShadingVariantInfo*>& variants,
                                    TraceHitRecords* records) {
  std::vector<std::string> channels = {"R", "G", "B", "A"};
  for (std::string& name : aovChannelNames(settings_.aovs)) channels.push_back(std::move(name));
  requireMemory(estimateImageBytes(width_, height_, channels.size(), variants.size()),
                std::to_string(variants.size()) + " image(s) of " + std::to_string(width_) + "x" +
                    std::to_string(height_) + " pixels and " + std::to_string(channels.size()) +
                    " channels");
  std::vector<Image> images(variants.size(), Image(width_, height_, channels));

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
  for (bool flattened : {false, true}) {
    std::vector<const ShadingVariantInfo*> selected;
    std::vector<Image*> targets;
    for (std::size_t v = 0; v < variants.size(); ++v)
      if (variants[v]->tracesFlattenedScene == flattened) {
        selected.push_back(variants[v]);
        targets.push_back(&images[v]);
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
    trace(t, selected, targets, hits, double(group) / groups, 1.0 / groups);
    renderSeconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - traceStart).count();
    ++group;
  }
  stats_.renderSeconds += renderSeconds;
  return images;
}

void Renderer::trace(Traced& t, const std::vector<const ShadingVariantInfo*>& variants,
                     std::vector<Image*>& images, HitRecords* records, double progressBase,
                     double progressShare) {
  const PinholeCamera camera(scene_.camera, width_, height_);
  const glm::mat4 clipFromWorld(camera.clipFromView() * camera.viewFromWorld());
  const ShadingContext context =
      makeShadingContext(*t.scene, *t.transforms, glm::vec3(camera.eye()), clipFromWorld);
  std::vector<std::unique_ptr<ShadingVariant>> shaders;
  for (const ShadingVariantInfo* info : variants) shaders.push_back(info->create(context));
  const HitFilter filter =
      settings_.primaryFilter ? settings_.primaryFilter(*t.scene, *t.transforms) : HitFilter();
  const EmbreeScene& embree = *t.embree;

  const TileGrid grid{width_, height_, std::max(1, settings_.tileSize)};
  const int tileCount = grid.count();
  const int spp = settings_.spp;
  const unsigned aovs = settings_.aovs;
  const std::size_t variantCount = shaders.size();
  const glm::vec3 background(scene_.background.value_or(glm::dvec3(0.0)));
  std::atomic<std::uint64_t> primaryTotal{0}, shadowTotal{0};
  std::atomic<int> tilesDone{0};
  std::atomic<bool> cancelled{false};

  const HitFilter* filterPointer = filter ? &filter : nullptr;
  constexpr int kPacket = EmbreeScene::kPacketSize;
  auto traceRays = [&](const Ray* rays, Hit* hits, int n) {
    if (settings_.packets) {
      embree.intersectPacket(rays, hits, n, filterPointer);
    } else {
      for (int k = 0; k < n; ++k)
        hits[k] = filter ? embree.intersect(rays[k], filter) : embree.intersect(rays[k]);
    }
  };

  // Rows of a tile go in runs of neighbouring pixels: one Embree packet each, or one ray at a time.
  auto tileFinished = [&] {
    const int done = ++tilesDone;
    if (settings_.progress) settings_.progress(progressBase + progressShare * done / tileCount);
  };
  // False when cancelled part-way: the tile is incomplete.
  auto renderTile = [&](int tileIndex) {
    const auto [x0, y0, x1, y1] = grid.rect(tileIndex);
    std::vector<signed char> cache(context.lights.size());
    std::uint64_t primary = 0, shadow = 0;
    ShadowRays shadows(embree, context, cache, shadow, settings_.smoothShadowStart);
    std::vector<glm::vec3> sum(variantCount * kPacket);
    int covered[kPacket];
    // This packet's hit records, every sample of each pixel, kept until its pixels are done.
    const std::size_t litWords = litWordsFor(context.lights.size());
    std::vector<SampleHit> sampleHits(records ? std::size_t(kPacket) * spp : 0);
    std::vector<std::uint64_t> sampleLit(sampleHits.size() * litWords);
    Ray rays[kPacket], centreRays[kPacket];
    Hit hits[kPacket], centreHits[kPacket];
    for (int j = y0; j < y1; ++j) {
      if (settings_.cancel && settings_.cancel->load()) {  // a tile of many samples takes long
        cancelled = true;
        return false;
      }
      for (int i0 = x0; i0 < x1; i0 += kPacket) {
        const int n = std::min(kPacket, x1 - i0);
        std::fill(sum.begin(), sum.end(), glm::vec3(0.f));
        std::fill_n(covered, n, 0);
        for (int s = 0; s < spp; ++s) {
          for (int k = 0; k < n; ++k) {
            const glm::dvec2 offset = sampleOffset(settings_.seed, i0 + k, j, width_, s, spp);
            rays[k] = camera.generateRay(i0 + k, j, offset.x, offset.y);
          }
          traceRays(rays, hits, n);
          primary += static_cast<std::uint64_t>(n);
          for (int k = 0; k < n; ++k) {
            const std::size_t sample = std::size_t(k) * spp + s;
            if (records) {  // a miss: no hit, no lights
              sampleHits[sample] = SampleHit{};
              std::fill_n(sampleLit.data() + sample * litWords, litWords, 0);
            }
            if (!hits[k].valid()) {
              for (std::size_t v = 0; v < variantCount; ++v) sum[v * kPacket + k] += background;
              continue;
            }
            ++covered[k];
            SurfacePoint point = surfacePoint(*t.scene, *t.transforms, rays[k], hits[k]);
            const glm::vec3 ngWorld =
                normalWorldFromObject((*t.transforms)[hits[k].instance], point.ngObject);
            const float facing =
                settings_.twoSided ? faceTheViewer(point, ngWorld, rays[k].direction) : 1.f;
            shadows.reset(point, {hits[k].u, hits[k].v}, ngWorld, facing);
            for (std::size_t v = 0; v < variantCount; ++v)
              sum[v * kPacket + k] += shaders[v]->shade(point, shadows);
            if (records)
              sampleHits[sample] =
                  recordSample(context, point, shadows, sampleLit.data() + sample * litWords);
          }
        }
        if (aovs) {
          if (spp == 1) {  // sample 0 went through the pixel centre already
            std::copy_n(rays, n, centreRays);
            std::copy_n(hits, n, centreHits);
          } else {
            for (int k = 0; k < n; ++k) centreRays[k] = camera.generateRay(i0 + k, j, 0.5, 0.5);
            traceRays(centreRays, centreHits, n);
            primary += static_cast<std::uint64_t>(n);
          }
        }
        for (int k = 0; k < n; ++k) {
          for (std::size_t v = 0; v < variantCount; ++v) {
            float* out = images[v]->at(i0 + k, j);
            const glm::vec3 color = sum[v * kPacket + k] / float(spp);
            out[0] = color.r;
            out[1] = color.g;
            out[2] = color.b;
            out[3] = float(covered[k]) / float(spp);
          }
          if (aovs)
            writeAovs(*t.scene, *t.transforms, centreRays[k], centreHits[k], aovs, images, i0 + k,
                      j);
          if (records)
            records->setPixel(i0 + k, j, sampleHits.data() + std::size_t(k) * spp,
                              sampleLit.data() + std::size_t(k) * spp * litWords);
        }
      }
    }
    primaryTotal += primary;
    shadowTotal += shadow;
    return true;
  };
  auto isCancelled = [&] {
    if (settings_.cancel && settings_.cancel->load()) cancelled = true;
    return cancelled.load();
  };

  if (TileSchedule* schedule = settings_.tiles) {
    schedule->beginPass(TilePass{grid, images, tileFinished, records});
    struct EndPass {  // also when a worker throws: the schedule must let go of the images
      TileSchedule* schedule;
      ~EndPass() { schedule->endPass(); }
    } endPass{schedule};
    // Each worker pulls tiles until the schedule has none left for this process.
    tbb::task_arena arena = arenaOf(settings_.threads);
    arena.execute([&] {
      tbb::parallel_for(0, arena.max_concurrency(), [&](int) {
        for (int index = schedule->nextTile(); index >= 0 && !isCancelled();
             index = schedule->nextTile()) {
          if (!renderTile(index)) return;
          schedule->tileDone(index);
          tileFinished();
        }
      });
    });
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
}

}  // namespace covariant
