// Micro-benchmarks: normal matrices per instance, the per-hit normal mapping, the sampler, shading
// per sample.

#include <covariant/geometry/normal_matrix.h>
#include <covariant/renderer/camera.h>
#include <covariant/renderer/culling.h>
#include <covariant/renderer/instance_transforms.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/renderer/sobol_sampler.h>
#include <covariant/scenes/instance_grid.h>
#include "shadow_start.h"
#include "surface_points.h"

#include <cstdio>
#include <memory>
#include <random>

#include <covariant/bench/harness.h>
#include <covariant/bench/sections.h>

namespace covariant {

namespace {

constexpr std::size_t kBatch = 4096;  // items per timed iteration: big enough to amortise the loop

std::vector<glm::mat3> linearParts(GridTransform kind, std::size_t count) {
  const Scene grid = makeInstanceGrid(count, kind, 7, 8);
  std::vector<glm::mat3> result;
  for (const Instance& instance : grid.instances) result.emplace_back(instance.worldFromObject.A);
  return result;
}

// A case timing `out[i] = f(i)` over the whole batch `out`, per iteration.
template <typename Out, typename F>
MicroCase batchCase(std::string name, std::vector<Out>& out, F f) {
  return {std::move(name), static_cast<std::int64_t>(out.size()),
          [&out, f](benchmark::State& state) {
            for (auto _ : state) {
              for (std::size_t i = 0; i < out.size(); ++i) out[i] = f(i);
              benchmark::DoNotOptimize(out.data());
              benchmark::ClobberMemory();
            }
          }};
}

// The names of `cases`, in order, for printRows and caseRows.
std::vector<std::string> caseNames(const std::vector<MicroCase>& cases) {
  std::vector<std::string> names;
  for (const MicroCase& c : cases) names.push_back(c.name);
  return names;
}

// One JSON row per case: {nameKey: name, valueKey: median, "spread": ...}.
nlohmann::ordered_json caseRows(const std::vector<std::string>& names,
                                const std::vector<Spread>& spreads, const char* nameKey,
                                const char* valueKey) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < names.size(); ++i)
    rows.push_back(
        {{nameKey, names[i]}, {valueKey, spreads[i].median}, {"spread", toJson(spreads[i])}});
  return rows;
}

class EveryLightVisible final : public LightVisibility {
 public:
  bool visible(std::size_t) override { return true; }
  const EmitterSamples& emitterSamples() override { return none_; }  // no sampled lights

 private:
  EmitterSamples none_;
};

void printRows(std::FILE* out, const char* title, const char* unit,
               const std::vector<std::string>& names, const std::vector<Spread>& spreads) {
  std::fprintf(out, "\n%s (%s, median [min, max] of %d)\n", title, unit,
               spreads.empty() ? 0 : spreads[0].repetitions);
  for (std::size_t i = 0; i < names.size(); ++i)
    std::fprintf(out, "  %-18s %10.3f  [%.3f, %.3f]\n", names[i].c_str(), spreads[i].median,
                 spreads[i].min, spreads[i].max);
}

// The shadow-terminator fix's own cost, paid once per shaded point that casts a shadow ray (the
// same start serves every light): vertices and normals fetched and mapped to world space, then
// projected (shadow_start.h). Random triangles of the grid's smooth spheres, random barycentrics.
Spread benchSmoothShadowStart(const Scene& grid, const std::vector<InstanceTransforms>& transforms,
                              const std::vector<std::uint32_t>& instance, bool quick) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> unit(0.f, 1.f);
  const std::size_t triangles = grid.prototypes[0].mesh.triangles.size();
  std::vector<SurfacePoint> points(kBatch);
  std::vector<glm::vec2> uvs(kBatch);
  for (std::size_t i = 0; i < kBatch; ++i) {
    SurfacePoint& p = points[i];
    p.instance = instance[i];
    p.primitive = static_cast<std::uint32_t>(rng() % triangles);
    const float u = unit(rng), v = unit(rng) * (1.f - u);
    uvs[i] = {u, v};
    const TriangleMesh& mesh = grid.prototypes[0].mesh;
    const glm::uvec3 t = mesh.triangles[p.primitive];
    const InstanceTransforms& m = transforms[p.instance];
    p.pWorld = linearOf(grid.instances[p.instance].worldFromObject) *
                   ((1.f - u - v) * mesh.positions[t.x] + u * mesh.positions[t.y] +
                    v * mesh.positions[t.z]) +
               m.translation;
  }
  std::vector<glm::vec3> out(kBatch);
  const std::vector<MicroCase> cases = {batchCase("smooth_start", out, [&](std::size_t i) {
    return smoothShadowStart(grid, transforms, points[i], uvs[i], 1.f);
  })};
  return runMicroBenchmarks(cases, quick).front();
}

}  // namespace

nlohmann::ordered_json benchNormalMatrix(const BenchOptions& options) {
  const std::vector<glm::mat3> anisotropic = linearParts(GridTransform::kShear, kBatch);
  const std::vector<glm::mat3> rigid = linearParts(GridTransform::kRigid, kBatch);
  std::vector<glm::mat4> full;
  for (std::size_t i = 0; i < kBatch; ++i) {
    glm::mat4 m(anisotropic[i]);
    m[3] = glm::vec4(1.f, 2.f, 3.f, 1.f);
    full.push_back(m);
  }
  std::vector<glm::mat3> out(kBatch);
  const std::vector<MicroCase> cases = {
      batchCase("inverse-4x4", out, [&](std::size_t i) { return inverseTransposeVia4x4(full[i]); }),
      batchCase("inverse-3x3", out,
                [&](std::size_t i) { return inverseTranspose(anisotropic[i]); }),
      batchCase("adjoint", out, [&](std::size_t i) { return orientedCofactor(anisotropic[i]); }),
      // A^T A = I: the normal matrix is A itself (eq. 13), what makeInstanceRecord does.
      batchCase("rigid", out,
                [&](std::size_t i) {
                  return normalMatrixOf(rigid[i], TransformClass{MetricClass::kRigid, false});
                }),
  };
  const std::vector<Spread> spreads = runMicroBenchmarks(cases, options.quick);
  const std::vector<std::string> names = caseNames(cases);
  const nlohmann::ordered_json rows = caseRows(names, spreads, "method", "ns_per_instance");
  if (options.print) printRows(options.out, "normal_matrix", "ns per instance", names, spreads);
  return rows;
}

nlohmann::ordered_json benchHitTransform(const BenchOptions& options) {
  const Scene grid = makeInstanceGrid(10000, GridTransform::kAnisotropic, 11, 8);
  const std::vector<InstanceTransforms> transforms = makeInstanceTransforms(grid);
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<std::uint32_t> pick(
      0, static_cast<std::uint32_t>(transforms.size() - 1));
  std::normal_distribution<float> normal(0.f, 1.f);
  std::vector<std::uint32_t> instance(kBatch);
  std::vector<Normal3f> ng(kBatch), out(kBatch);
  for (std::size_t i = 0; i < kBatch; ++i) {
    instance[i] = pick(rng);
    ng[i] = {normal(rng), normal(rng), normal(rng)};
  }
  const std::vector<MicroCase> cases = {batchCase("hit_transform", out, [&](std::size_t i) {
    return normalWorldFromObject(transforms[instance[i]], ng[i]);
  })};
  const Spread spread = runMicroBenchmarks(cases, options.quick).front();
  if (options.print)
    printRows(options.out, "hit_transform", "ns per hit, A^{-T} Ng then normalise",
              {"hit_transform"}, {spread});
  const Spread smooth = benchSmoothShadowStart(grid, transforms, instance, options.quick);
  if (options.print)
    printRows(options.out, "smooth_shadow_start",
              "ns per shaded point, the terminator fix's extra work", {"smooth_start"}, {smooth});
  return {{"ns_per_hit", spread.median},
          {"spread", toJson(spread)},
          {"smooth_shadow_start_ns", smooth.median},
          {"smooth_shadow_start_spread", toJson(smooth)}};
}

nlohmann::ordered_json benchSampler(const BenchOptions& options) {
  // The draws of path-traced pixels in random order: each its pixel's sequence, a dimension pair
  // of one of the first five vertices and a sample index below 1024.
  constexpr std::uint32_t kDimensions = atDepth(kBounceLobeDimension, 4) + 1;
  std::mt19937_64 rng(9);
  std::vector<std::uint64_t> sequences(kBatch);
  std::vector<std::uint32_t> dimensions(kBatch), indices(kBatch);
  for (std::size_t i = 0; i < kBatch; ++i) {
    sequences[i] = pixelSequence(0, rng() % (1024 * 1024));
    dimensions[i] = static_cast<std::uint32_t>(rng() % kDimensions);
    indices[i] = static_cast<std::uint32_t>(rng() % 1024);
  }
  std::vector<glm::dvec2> out(kBatch);
  const std::vector<MicroCase> cases = {batchCase("sobol_sample_2d", out, [&](std::size_t i) {
    return sobolSample2D(sequences[i], dimensions[i], indices[i]);
  })};
  const Spread spread = runMicroBenchmarks(cases, options.quick).front();
  if (options.print)
    printRows(options.out, "sampler", "ns per 2D sample, sobolSample2D", {"sobol_sample_2d"},
              {spread});
  return {{"ns_per_sample", spread.median}, {"spread", toJson(spread)}};
}

namespace {

// The shading section's scene: the anisotropic grid (phong clay), its key and ambient lights and
// a point light.
Scene shadingScene() {
  Scene scene = makeInstanceGrid(1000, GridTransform::kAnisotropic, 5, 8);
  Light point;
  point.type = LightType::kPoint;
  point.position = {2.0, 6.0, -4.0};
  point.intensity = 30.0;
  scene.lights.push_back(point);
  return scene;
}

// Every registered variant shading the same points of `scene`, one row per variant.
nlohmann::ordered_json shadingRows(const Scene& scene, const BenchOptions& options,
                                   const char* title) {
  // Shading arithmetic alone: every light visible, no shadow rays.
  const std::vector<InstanceTransforms> transforms = makeInstanceTransforms(scene);
  const PinholeCamera camera(scene.camera, scene.camera.width, scene.camera.height);
  const ShadingContext context =
      makeShadingContext(scene, transforms, glm::vec3(camera.eye()),
                         glm::mat4(camera.clipFromView() * camera.viewFromWorld()));
  std::vector<SurfacePoint> points = sampleSurfacePoints(scene, transforms, kBatch * 4, 42);
  for (SurfacePoint& p : points) p.from = context.eye;  // seen from the camera
  const ShadingRegistry registry = ShadingRegistry::builtIn();
  std::vector<std::unique_ptr<ShadingVariant>> shaders;
  EveryLightVisible visibility;
  std::vector<MicroCase> cases;
  for (const ShadingVariantInfo& info : registry.all()) {
    shaders.push_back(info.create(context));
    cases.push_back({info.name, static_cast<std::int64_t>(points.size()),
                     [&, shader = shaders.back().get()](benchmark::State& state) {
                       for (auto _ : state) {
                         glm::vec3 sum(0.f);
                         for (const SurfacePoint& p : points) sum += shader->shade(p, visibility);
                         benchmark::DoNotOptimize(sum);
                       }
                     }});
  }
  const std::vector<Spread> spreads = runMicroBenchmarks(cases, options.quick);
  const std::vector<std::string> names = caseNames(cases);
  const nlohmann::ordered_json rows = caseRows(names, spreads, "space", "ns_per_sample");
  if (options.print)
    printRows(options.out, title, "ns per sample, 3 lights, no shadow rays", names, spreads);
  return rows;
}

}  // namespace

nlohmann::ordered_json benchShading(const BenchOptions& options) {
  return shadingRows(shadingScene(), options, "shading");
}

nlohmann::ordered_json benchShadingGgx(const BenchOptions& options) {
  Scene scene = shadingScene();
  for (Material& material : scene.materials) {  // a half-metallic, fairly smooth base colour
    material.type = MaterialType::kPbr;
    material.metallic = 0.5;
    material.roughness = 0.4;
  }
  return shadingRows(scene, options, "shading_ggx");
}

nlohmann::ordered_json benchCulling(const BenchOptions& options) {
  // A whole pass per space over every triangle of every instance, per-instance setup included.
  const Scene scene = makeInstanceGrid(options.quick ? 200 : 2000, GridTransform::kShear, 13, 8);
  const CullWorkload workload(scene);
  const CullCamera camera = cullCameraOf(scene.camera);
  std::vector<MicroCase> cases;
  std::vector<std::vector<std::uint8_t>> backFacing(std::size(kAllCullSpaces));
  for (std::size_t k = 0; k < std::size(kAllCullSpaces); ++k) {
    const CullSpace space = kAllCullSpaces[k];
    cases.push_back({std::string(toString(space)), static_cast<std::int64_t>(workload.triangles()),
                     [&, space, k](benchmark::State& state) {
                       for (auto _ : state) {
                         workload.classify(space, camera, backFacing[k]);
                         benchmark::DoNotOptimize(backFacing[k].data());
                         benchmark::ClobberMemory();
                       }
                     }});
  }
  const std::vector<Spread> spreads = runMicroBenchmarks(cases, options.quick);
  const std::vector<std::string> names = caseNames(cases);
  const nlohmann::ordered_json rows = caseRows(names, spreads, "space", "ns_per_triangle");
  if (options.print)
    printRows(
        options.out, "culling",
        ("ns per triangle, " + std::to_string(workload.triangles()) + " triangles, setup included")
            .c_str(),
        names, spreads);
  return rows;
}

}  // namespace covariant
