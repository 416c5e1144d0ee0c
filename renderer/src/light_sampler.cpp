#include "light_sampler.h"

#include <covariant/geometry/brdf_sampling.h>
#include <covariant/renderer/sobol_sampler.h>

#include "bounce_sampling.h"
#include "lighting.h"
#include "sample_hash.h"
#include "surface_hit.h"
#include "variants/mapped_normal.h"

#include <cmath>

namespace covariant {

namespace {

// The ray from the surface point along `direction`, stepped off the surface; false where the
// direction enters the surface (behind its geometric normal, which faces the viewer): surfaces are
// opaque to the light they reflect. The shading normal may still face such a direction, and on a
// curved emitter (or a smooth mesh next to one) the ray would start inside and see the emitter's
// own inner side: light no renderer of opaque surfaces shows, which only rounding then decides.
bool offsetRay(const SampleOrigin& origin, const glm::vec3& direction, Ray& ray) {
  if (!(dot(origin.ng, direction) > 0.f)) return false;
  ray.origin = origin.start + origin.ng.asVector() * origin.epsilon;
  ray.direction = direction;
  return true;
}

}  // namespace

glm::vec3 LightSampler::radianceAt(const AreaLights::Point& p) const {
  const std::uint32_t material = context_.scene->instances[p.instance].material;
  return context_.materials[material].emission *
         emissionTextureAt(*context_.scene, p.instance, p.primitive, p.barycentrics);
}

void LightSampler::lightSample(const SampleOrigin& origin, const glm::dvec2& u, double select,
                               EmitterSample& out, std::uint64_t& rays) const {
  const AreaLights::Point p = lights_.sample(select, u);
  out.technique = EmitterSample::Technique::kLight;
  out.position = p.position;
  out.normal = p.normal;
  out.lightPdf = p.areaPdf;
  out.radiance = radianceAt(p);
  out.present = false;
  if (!(glm::dot(out.radiance, out.radiance) > 0.f)) return;
  Ray ray;
  if (!offsetRay(origin, glm::vec3(p.position - glm::dvec3(origin.start)), ray)) return;
  // From the stepped-off origin, and short of the emitter's own triangle.
  const glm::vec3 d(p.position - glm::dvec3(ray.origin));
  const float distance = glm::length(d);
  if (!(distance > 0.f)) return;
  ray.direction = d / distance;
  ray.tfar = distance * (1.f - 1e-4f);
  ray.key = rayKey(origin.key, 1 + context_.lights.size());
  ++rays;
  out.present = !(filter_ ? embree_.occluded(ray, *filter_) : embree_.occluded(ray));
}

void LightSampler::brdfSample(const SurfacePoint& point, const SampleOrigin& origin,
                              const glm::dvec2& u, double lobe, EmitterSample& out,
                              std::uint64_t& rays) const {
  out.technique = EmitterSample::Technique::kBrdf;
  out.present = false;
  const PreparedMaterial m = materialAt(context_, point);
  if (m.type == MaterialType::kPbr && m.unlit) return;
  // The direction sampling frame is built around the unit normal, read as a vector by name.
  const glm::vec3 n = normalize(referenceNormal(context_, point)).asVector();
  const glm::vec3 v = glm::normalize(point.from - point.pWorld);
  const glm::vec3 l =
      brdfDirection(m, point, n, v, specularProbability(m, point), glm::vec2(u), float(lobe));
  if (!(glm::dot(l, l) > 0.f)) return;
  Ray ray;
  if (!offsetRay(origin, glm::normalize(l), ray)) return;
  ray.key = rayKey(origin.key, 2 + context_.lights.size());
  ++rays;
  const Hit hit = filter_ ? embree_.intersect(ray, *filter_) : embree_.intersect(ray);
  if (!hit.valid()) return missEnvironment(origin.ng, glm::dvec3(ray.direction), out);
  hitEmitter(hit, out);
}

void LightSampler::hitEmitter(const Hit& hit, EmitterSample& out) const {
  const AreaLights::Point p = lights_.at(hit.instance, hit.primitive, {hit.u, hit.v});
  if (!(p.areaPdf > 0.f)) return;
  out.position = p.position;
  out.normal = p.normal;
  out.lightPdf = p.areaPdf;
  out.radiance = radianceAt(p);
  out.present = glm::dot(out.radiance, out.radiance) > 0.f;
}

void LightSampler::missEnvironment(const Normal3f& lit, const glm::dvec3& direction,
                                   EmitterSample& out) const {
  const EnvironmentLight* environment = context_.environment.get();
  if (!environment) return;
  out.atInfinity = true;
  out.position = direction;
  out.radiance = glm::vec3(environment->radiance(direction));
  // The density of the environment's own sample (tile_tracer.cpp) for the side lit.
  out.lightPdf = static_cast<float>(environment->pdf(direction, glm::dvec3(lit.asVector())));
  out.present = glm::dot(out.radiance, out.radiance) > 0.f;
}

EmitterSample LightSampler::continuationSample(const Hit& hit, const glm::dvec3& direction,
                                               const Normal3f& lit) const {
  EmitterSample out;
  out.technique = EmitterSample::Technique::kBrdf;
  if (hit.valid())
    hitEmitter(hit, out);
  else
    missEnvironment(lit, direction, out);
  return out;
}

void LightSampler::draw(const SurfacePoint& point, const SampleOrigin& origin, EmitterSamples& out,
                        std::uint64_t& rays, const EmitterSample* brdf) const {
  // Each vertex of a path draws its own numbers (sobol_sampler.h: atDepth).
  const auto draw2D = [&](std::uint32_t dimension) {
    return sobolSample2D(origin.sequence, atDepth(dimension, point.depth), origin.index);
  };
  const glm::dvec2 choices = draw2D(kLightChoiceDimension);
  out = EmitterSamples{};
  if (techniques_ != LightTechniques::kBrdfOnly && !lights_.empty())
    lightSample(origin, draw2D(kEmitterPointDimension), choices.x, out.light, rays);
  if (techniques_ != LightTechniques::kLightOnly && !brdf)
    brdfSample(point, origin, draw2D(kBrdfDirectionDimension), choices.y, out.brdf, rays);
  out.light.weighted = out.brdf.weighted = techniques_ == LightTechniques::kMis;
  if (brdf) useBrdfSample(*brdf, out.brdf);
}

void LightSampler::useBrdfSample(const EmitterSample& given, EmitterSample& out) const {
  out = techniques_ == LightTechniques::kLightOnly ? EmitterSample{} : given;
  out.weighted = techniques_ == LightTechniques::kMis;
}

}  // namespace covariant
