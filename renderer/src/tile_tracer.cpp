#include "tile_tracer.h"

#include <covariant/geometry/shading_math.h>
#include <covariant/renderer/sample_offset.h>
#include <covariant/renderer/sobol_sampler.h>

#include "sample_hash.h"
#include "surface_hit.h"

#include <algorithm>
#include <glm/gtc/constants.hpp>

namespace covariant {

TileTracer::TileTracer(const TraceJob& job)
    : job_(job),
      cache_(job.context.lights.size()),
      sampler_(job.areaLights ? std::make_optional<LightSampler>(job.embree, job.context,
                                                                 *job.areaLights, job.shadowFilter,
                                                                 job.settings.lightTechniques)
                              : std::nullopt),
      shadows_(job.embree, job.context, cache_, shadow_, job.settings.smoothShadowStart,
               job.shadowFilter, sampler_ ? &*sampler_ : nullptr),
      paths_(job.settings.integrator == Integrator::kPath
                 ? std::make_optional<PathTracer>(job, sampler_ ? &*sampler_ : nullptr)
                 : std::nullopt),
      pathRecords_(job.paths ? job.shaders.size() : 0),
      sum_(job.shaders.size() * kPacket),
      half_(samplesInRounds(job.settings) ? sum_.size() : 0),
      squares_(job.settings.aovs & kAovVariance ? sum_.size() : 0),
      tally_(!half_.empty() || !squares_.empty()),
      varianceChannel_(aovChannel(job.settings.aovs, kAovVariance)),
      samplesChannel_(aovChannel(job.settings.aovs, kAovSamples)),
      litWords_(litWordsFor(job.context.lights.size())),
      sampleHits_(job.records ? std::size_t(kPacket) * job.settings.spp : 0),
      sampleLit_(sampleHits_.size() * litWords_),
      keyed_(job.filter || job.shadowFilter) {}

// Calls visit(block, rect) for the kColumns x kRows squares of `rect`, row by row; false when
// cancelled before the end.
template <typename Visit>
bool TileTracer::forEachBlock(const TileGrid::Rect& rect, Visit&& visit) {
  for (int j0 = rect.y0; j0 < rect.y1; j0 += kRows) {
    const std::atomic<bool>* cancel = job_.settings.cancel;
    if (cancel && cancel->load()) return false;  // a tile of many samples takes long
    for (int i0 = rect.x0; i0 < rect.x1; i0 += kColumns) {
      Block block;
      for (int j = j0; j < std::min(j0 + kRows, rect.y1); ++j)
        for (int i = i0; i < std::min(i0 + kColumns, rect.x1); ++i) block.add(i, j);
      visit(block);
    }
  }
  return true;
}

bool TileTracer::render(const TileGrid::Rect& rect) {
  return forEachBlock(rect, [&](const Block& block) { renderBlock(block); });
}

void TileTracer::renderBlock(const Block& block) {
  std::fill(sum_.begin(), sum_.end(), glm::vec3(0.f));
  std::fill(squares_.begin(), squares_.end(), glm::dvec3(0.0));
  std::fill_n(covered_, block.n, 0);
  std::fill_n(samples_, block.n, job_.settings.spp);
  for (int s = 0; s < job_.settings.spp; ++s) shadeSample(block, s);
  if (job_.settings.aovs & kCentreAovs) traceCentres(block, true);
  writePixels(block);
}

bool TileTracer::renderRound(const TileGrid::Rect& rect, AdaptiveFilm& film, int begin, int end) {
  return forEachBlock(rect, [&](const Block& square) {
    Block block;  // the square's pixels still active, traced as one packet
    int index[kPacket];
    for (int k = 0; k < square.n; ++k) {
      const int p = film.index(square.i(k), square.j(k));
      if (!film.pixel(p).active) continue;
      index[block.n] = p;
      block.add(square.i(k), square.j(k));
    }
    if (block.n == 0) return;
    loadSums(block, film, index);  // the sums go on in the same order as in one go
    for (int s = begin; s < end; ++s) shadeSample(block, s);
    const std::size_t variants = job_.shaders.size();
    for (int k = 0; k < block.n; ++k) {
      AdaptiveFilm::Pixel& pixel = film.pixel(index[k]);
      pixel.samples = end;
      pixel.covered = covered_[k];
      for (std::size_t v = 0; v < variants; ++v) {
        film.sums(index[k])[v] = sum_[v * kPacket + k];
        film.halves(index[k])[v] = half_[v * kPacket + k];
        if (!squares_.empty()) film.squares(index[k])[v] = squares_[v * kPacket + k];
      }
    }
  });
}

void TileTracer::loadSums(const Block& block, const AdaptiveFilm& film, const int* index) {
  const std::size_t variants = job_.shaders.size();
  for (int k = 0; k < block.n; ++k) {
    const AdaptiveFilm::Pixel& pixel = film.pixel(index[k]);
    covered_[k] = pixel.covered;
    samples_[k] = pixel.samples;
    for (std::size_t v = 0; v < variants; ++v) {
      sum_[v * kPacket + k] = film.sums(index[k])[v];
      if (!half_.empty()) half_[v * kPacket + k] = film.halves(index[k])[v];
      if (!squares_.empty()) squares_[v * kPacket + k] = film.squares(index[k])[v];
    }
  }
}

void TileTracer::writeFilm(const TileGrid::Rect& rect, const AdaptiveFilm& film) {
  forEachBlock(rect, [&](const Block& block) {
    int index[kPacket];
    for (int k = 0; k < block.n; ++k) index[k] = film.index(block.i(k), block.j(k));
    loadSums(block, film, index);
    if (job_.settings.aovs & kCentreAovs) traceCentres(block, false);
    writePixels(block);
  });
}

void TileTracer::traceRays(const Ray* rays, Hit* hits, int n) {
  if (job_.settings.packets) {
    job_.embree.intersectPacket(rays, hits, n, job_.filter);
  } else {
    for (int k = 0; k < n; ++k)
      hits[k] = job_.filter ? job_.embree.intersect(rays[k], *job_.filter)
                            : job_.embree.intersect(rays[k]);
  }
  primary_ += static_cast<std::uint64_t>(n);
}

void TileTracer::shadeSample(const Block& block, int s) {
  const int spp = job_.settings.spp;
  for (int k = 0; k < block.n; ++k) {
    const int i = block.i(k), j = block.j(k);
    offsets_[k] = sampleOffset(job_.settings.seed, i, j, job_.camera.width(), s, spp);
    rays_[k] = job_.camera.generateRay(i, j, offsets_[k].x, offsets_[k].y);
    if (keyed_) {  // only filters read the keys
      sampleKeys_[k] = sampleKey(job_.settings.seed, pixelIndex(i, j), s);
      rays_[k].key = rayKey(sampleKeys_[k], 0);
    }
  }
  traceRays(rays_, hits_, block.n);
  for (int k = 0; k < block.n; ++k) {
    const std::size_t sample = std::size_t(k) * spp + s;
    if (job_.records) {  // a miss: no hit, no lights
      sampleHits_[sample] = SampleHit{};
      std::fill_n(sampleLit_.data() + sample * litWords_, litWords_, 0);
    }
    if (hits_[k].valid()) {
      shadeHit(k, s, sample, PixelSample{&job_.camera, block.i(k), block.j(k), offsets_[k]});
    } else {
      const glm::vec3 seen =
          job_.missEnvironment
              ? glm::vec3(job_.missEnvironment->radiance(glm::dvec3(rays_[k].direction)))
              : job_.background;
      for (std::size_t v = 0; v < job_.shaders.size(); ++v) add(v, k, s, seen);
    }
  }
}

void TileTracer::tally(std::size_t at, int s, const glm::vec3& colour) {
  if (!half_.empty() && inHalfBuffer(s)) half_[at] += colour;
  if (!squares_.empty()) squares_[at] += glm::dvec3(colour) * glm::dvec3(colour);
}

void TileTracer::shadeHit(int k, int s, std::size_t sample, const PixelSample& pixel) {
  ++covered_[k];
  const Hit hit = refinedHit(job_.scene, rays_[k], hits_[k]);
  SurfacePoint point = surfacePoint(job_.scene, job_.transforms, rays_[k], hit, pixel);
  const Normal3f ngWorld = normalWorldFromObject(job_.transforms[hit.instance], point.ngObject);
  const float facing =
      job_.settings.twoSided ? faceTheViewer(point, ngWorld, rays_[k].direction) : 1.f;
  const std::uint64_t sequence = pixelSequence(job_.settings.seed, pixelIndex(pixel.i, pixel.j));
  const std::uint32_t index = static_cast<std::uint32_t>(s);
  const Normal3f lit = ngWorld * facing;
  shadows_.reset(point, {hit.u, hit.v}, ngWorld, facing, sampleKeys_[k], sequence, index,
                 job_.context.environment ? environmentSample(job_.context.environment.get(),
                                                              job_.settings.lightTechniques,
                                                              sequence, index, 0, lit.asVector())
                                          : EnvironmentSample{});
  for (std::size_t v = 0; v < job_.shaders.size(); ++v) {
    add(v, k, s,
        paths_ ? shadePath(v, point, lit, sampleKeys_[k], sequence, index)
               : job_.shaders[v]->shade(point, shadows_));
    if (job_.records && paths_ && v == 0)  // each variant's own BRDF sample: the first's
      sampleHits_[sample] =
          recordSample(job_.context, point, shadows_, sampleLit_.data() + sample * litWords_);
  }
  if (job_.paths) {
    PathBounce camera;
    camera.instance = hit.instance;
    camera.primitive = hit.primitive;
    camera.grazing =
        std::abs(dot(normalize(ngWorld), glm::normalize(rays_[k].direction))) < kGrazingCosine;
    tallyPaths(pixel, s, camera);
  }
  if (job_.records && !paths_)
    sampleHits_[sample] =
        recordSample(job_.context, point, shadows_, sampleLit_.data() + sample * litWords_);
}

glm::vec3 TileTracer::shadePath(std::size_t v, const SurfacePoint& point, const Normal3f& lit,
                                std::uint64_t key, std::uint64_t sequence, std::uint32_t index) {
  const ShadingVariant& variant = *job_.shaders[v];
  // The path's first continuation is the BRDF-technique sample of the camera's hit too.
  const std::optional<PathTracer::Continuation> first =
      paths_->fromCamera(variant, point, lit, key, sequence, index);
  if (first) paths_->giveBrdfSample(*first, lit, shadows_);
  const glm::vec3 direct = variant.shade(point, shadows_);
  if (!first) return direct;
  return direct + paths_->indirect(variant, point, lit, *first, key, sequence, index,
                                   job_.paths ? &pathRecords_[v] : nullptr);
}

// The sample's paths into validate's comparison, in the tally's order (path_forks.h).
void TileTracer::tallyPaths(const PixelSample& pixel, int s, const PathBounce& camera) {
  const TracePaths& paths = *job_.paths;
  for (const int order : {0, 1, 2})
    for (std::size_t v = 0; v < pathRecords_.size(); ++v)
      if (paths.tally->order(paths.variants[v]) == order)
        paths.tally->add(paths.variants[v], pixel.i, pixel.j, s, camera, pathRecords_[v]);
}

void TileTracer::traceCentres(const Block& block, bool reuseSample) {
  if (reuseSample && job_.settings.spp == 1) {  // sample 0 went through the pixel centre
    std::copy_n(rays_, block.n, centreRays_);
    std::copy_n(hits_, block.n, centreHits_);
    return;
  }
  for (int k = 0; k < block.n; ++k) {
    centreRays_[k] = job_.camera.generateRay(block.i(k), block.j(k), 0.5, 0.5);
    // A sample of its own, one past the shaded ones, for its coverage decisions.
    const int sample = job_.settings.spp;
    if (keyed_)
      centreRays_[k].key =
          rayKey(sampleKey(job_.settings.seed, pixelIndex(block.i(k), block.j(k)), sample), 0);
  }
  traceRays(centreRays_, centreHits_, block.n);
}

void TileTracer::writePixels(const Block& block) {
  const int spp = job_.settings.spp;
  for (int k = 0; k < block.n; ++k) {
    const int i = block.i(k), j = block.j(k);
    if (job_.settings.aovs & kCentreAovs)
      writeAovs(job_.scene, job_.transforms, centreRays_[k], centreHits_[k], job_.settings.aovs,
                job_.images, PixelSample{&job_.camera, i, j, glm::dvec2(0.5)});
    for (std::size_t v = 0; v < job_.shaders.size(); ++v) {
      float* out = job_.images[v]->at(i, j);
      const glm::vec3 color = sum_[v * kPacket + k] / float(samples_[k]);
      out[0] = color.r;
      out[1] = color.g;
      out[2] = color.b;
      out[3] = float(covered_[k]) / float(samples_[k]);
      if (varianceChannel_ >= 0) writeVariance(k, out + varianceChannel_, v);
      if (samplesChannel_ >= 0) out[samplesChannel_] = float(samples_[k]);
    }
    if (job_.records)
      job_.records->setPixel(i, j, sampleHits_.data() + std::size_t(k) * spp,
                             sampleLit_.data() + std::size_t(k) * spp * litWords_);
  }
}

// s^2 / n, s^2 = (sum c^2 - n mean^2) / (n - 1): the variance of the mean of n independent
// samples; in double, as the squares were summed, so that a flat pixel comes out 0, not noise.
void TileTracer::writeVariance(int k, float* out, std::size_t v) const {
  const double n = samples_[k];
  const glm::dvec3 mean = glm::dvec3(sum_[v * kPacket + k]) / n;
  const glm::dvec3 spread = squares_[v * kPacket + k] - n * mean * mean;
  const glm::dvec3 variance =
      n > 1.0 ? glm::max(spread, glm::dvec3(0.0)) / ((n - 1.0) * n) : glm::dvec3(0.0);
  for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(variance[c]);
}

}  // namespace covariant
