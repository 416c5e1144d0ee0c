#include "path_tracer.h"

#include <covariant/renderer/hit_records.h>
#include <covariant/renderer/sobol_sampler.h>

#include "sample_hash.h"
#include "surface_hit.h"
#include "tile_tracer.h"

#include <algorithm>
#include <glm/gtc/constants.hpp>

namespace covariant {

namespace {

// Whether a continuation ray hit a vertex where a rounding of its direction may find another
// surface or triangle: at a grazing angle, or next to a triangle's edge.
bool onTie(const Scene& scene, const Hit& hit, const Normal3f& ngWorld,
           const glm::vec3& direction) {
  if (std::abs(dot(normalize(ngWorld), direction)) < kGrazingCosine) return true;
  const Instance& instance = scene.instances[hit.instance];
  if (scene.prototypes[instance.prototype].kind != PrototypeKind::kTriangles) return false;
  return std::min(std::min(hit.u, hit.v), 1.f - hit.u - hit.v) < kEdgeBarycentric;
}

// PathBounce::lit of a vertex shaded with `visibility`.
std::uint64_t litSignature(const ShadingContext& context, const SurfacePoint& point,
                           LightVisibility& visibility) {
  std::vector<std::uint64_t> words(litWordsFor(context.lights.size()));
  recordSample(context, point, visibility, words.data());
  std::uint64_t hash = 0;
  for (const std::uint64_t w : words) hash = splitmix64(hash ^ w);
  if (!context.sampledLights) return hash;
  const EmitterSamples& e = visibility.emitterSamples();
  return splitmix64(hash ^ (e.light.present ? 1u : 0u) ^ (e.brdf.present ? 2u : 0u));
}

}  // namespace

BounceRandom bounceRandom(std::uint64_t sequence, std::uint32_t index, int depth) {
  const glm::dvec2 choices = sobolSample2D(sequence, atDepth(kBounceLobeDimension, depth), index);
  return {sobolSample2D(sequence, atDepth(kBounceDirectionDimension, depth), index), choices.x,
          choices.y};
}

std::uint64_t vertexKey(std::uint64_t sample, int depth) {
  return depth == 0 ? sample : splitmix64(sample ^ splitmix64(~std::uint64_t(depth)));
}

EnvironmentSample environmentSample(const EnvironmentLight* environment, LightTechniques techniques,
                                    std::uint64_t sequence, std::uint32_t index, int depth,
                                    const glm::vec3& lit) {
  if (!environment) return {};
  const EnvironmentLight::Sample e =
      environment->sample(sobolSample2D(sequence, atDepth(kEnvironmentDimension, depth), index),
                          glm::normalize(glm::dvec3(lit)));
  // BRDF rays that miss see the environment: they take its light alone, or share it by MIS.
  if (!(e.pdf > 0.0) || techniques == LightTechniques::kBrdfOnly) return {};
  return {glm::vec3(e.direction), glm::vec3(e.radiance / (glm::pi<double>() * e.pdf)),
          static_cast<float>(e.pdf), techniques == LightTechniques::kMis};
}

bool survivesRoulette(glm::vec3& throughput, int bounce, double u) {
  const float m = std::max(throughput.x, std::max(throughput.y, throughput.z));
  if (bounce < kRouletteStart || m >= 1.f) return true;
  if (!(u < double(m))) return false;  // also m <= 0 or NaN
  throughput /= m;
  return true;
}

PathTracer::PathTracer(const TraceJob& job, const LightSampler* sampler)
    : job_(job),
      cache_(job.context.lights.size()),
      visibility_(job.embree, job.context, cache_, shadow_, job.settings.smoothShadowStart,
                  job.shadowFilter, sampler),
      sampler_(sampler),
      brdfFromContinuation_(sampler &&
                            job.settings.lightTechniques != LightTechniques::kLightOnly) {}

PathTracer::Continuation PathTracer::leave(const ShadingVariant& variant, const Vertex& at,
                                           std::uint64_t key, std::uint64_t sequence,
                                           std::uint32_t index, int depth,
                                           const glm::vec3& throughput) {
  const BounceRandom u = bounceRandom(sequence, index, depth);
  Continuation out;
  out.bounce = variant.sampleBounce(at.point, u);
  // Surfaces are opaque to the light they reflect: no continuation into the surface.
  if (!out.bounce.present || !(dot(at.lit(), glm::vec3(out.bounce.direction)) > 0.f)) return out;
  out.throughput = throughput * out.bounce.weight;
  out.continues =
      depth < job_.settings.maxBounces && survivesRoulette(out.throughput, depth + 1, u.survive);
  // The continuation is also the BRDF technique's sample of the vertex's next-event
  // estimation, traced whether or not the path goes on.
  out.traced = out.continues || brdfFromContinuation_;
  if (!out.traced) return out;
  out.ray.origin = at.point.pWorld + at.lit().asVector() * shadowRayEpsilon(at.point.pWorld);
  out.ray.direction = glm::vec3(out.bounce.direction);
  out.ray.key = rayKey(vertexKey(key, depth + 1), 0);  // the key of the vertex it finds
  ++bounce_;
  const HitFilter* filter = job_.shadowFilter;  // alpha coverage, both sides: as shadow rays
  out.hit = filter ? job_.embree.intersect(out.ray, *filter) : job_.embree.intersect(out.ray);
  return out;
}

std::optional<PathTracer::Continuation> PathTracer::fromCamera(
    const ShadingVariant& variant, const SurfacePoint& point, const Normal3f& ng, std::uint64_t key,
    std::uint64_t sequence, std::uint32_t index) {
  if (job_.settings.maxBounces < 1) return std::nullopt;
  return leave(variant, Vertex{point, Hit{}, ng, 1.f}, key, sequence, index, 0, glm::vec3(1.f));
}

void PathTracer::giveBrdfSample(const Continuation& c, const Normal3f& lit,
                                ShadowRays& visibility) const {
  if (!brdfFromContinuation_) return;
  visibility.takeBrdfSample(c.traced ? sampler_->continuationSample(c.hit, c.ray.direction, lit)
                                     : EmitterSample{});
}

glm::vec3 PathTracer::indirect(const ShadingVariant& variant, const SurfacePoint& point,
                               const Normal3f& ng, Continuation next, std::uint64_t key,
                               std::uint64_t sequence, std::uint32_t index, PathRecord* record) {
  glm::vec3 radiance(0.f);
  Vertex at{point, Hit{}, ng, 1.f};
  if (record) record->bounces.clear();
  for (int depth = 1; depth <= job_.settings.maxBounces; ++depth) {
    PathBounce* r = record ? &record->bounces.emplace_back() : nullptr;
    if (r) {
      r->margin = next.bounce.margin;
      r->direction = glm::vec3(next.bounce.direction);
    }
    if (!next.continues || !next.hit.valid()) {  // no lobe, roulette, or the environment
      if (r) r->ended = true;
      break;
    }
    moveTo(next.ray, next.hit, depth, at);
    if (r) {
      r->instance = at.hit.instance;
      r->primitive = at.hit.primitive;
      r->grazing = onTie(job_.scene, at.hit, at.ngWorld, glm::vec3(next.bounce.direction));
    }
    const glm::vec3 throughput = next.throughput;
    next = leave(variant, at, key, sequence, index, depth, throughput);
    visibility_.reset(
        at.point, {at.hit.u, at.hit.v}, at.ngWorld, at.facing, vertexKey(key, depth), sequence,
        index,
        environmentSample(job_.context.environment.get(), job_.settings.lightTechniques, sequence,
                          index, depth, at.lit().asVector()));
    giveBrdfSample(next, at.lit(), visibility_);
    radiance += throughput * variant.shade(at.point, visibility_);
    if (r) r->lit = litSignature(job_.context, at.point, visibility_);
  }
  return radiance;
}

void PathTracer::moveTo(const Ray& ray, const Hit& hit, int depth, Vertex& at) const {
  at.hit = refinedHit(job_.scene, ray, hit);
  at.point = surfacePoint(job_.scene, job_.transforms, ray, at.hit, PixelSample{});
  at.point.depth = depth;
  at.ngWorld = normalWorldFromObject(job_.transforms[hit.instance], at.point.ngObject);
  // Two-sided as the camera's hit: a back face is shaded as a front facing the other way.
  at.facing = job_.settings.twoSided ? faceTheViewer(at.point, at.ngWorld, ray.direction) : 1.f;
}

}  // namespace covariant
