// Macro benchmarks: traversal against a bare Embree loop, thread scaling, and instance scaling.

#include <covariant/renderer/renderer.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/scenes/instance_grid.h>
#include "primary_rays.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include <covariant/bench/harness.h>
#include <covariant/bench/sections.h>

namespace covariant {

namespace {

double seconds(const std::function<void()>& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::size_t instanceBytes(const Scene& scene) {
  std::size_t bytes = scene.instances.size() * (sizeof(Instance) + sizeof(InstanceTransforms));
  for (const InstanceSource& source : scene.instanceSources)
    bytes +=
        sizeof(InstanceSource) + source.prefix.size() + source.glue.size() + source.suffix.size();
  return bytes;
}

// The traversal table: bare Embree, the renderer with packets and one ray at a time.
struct TraversalSpreads {
  Spread bare, renderer, overhead, single, singleOverhead;
};

void printTraversal(std::FILE* out, int width, int height, std::size_t instances,
                    const TraversalSpreads& s) {
  std::fprintf(out,
               "\ntraversal (%dx%d primary rays, %zu instances, Mrays/s median [min, max] of %d)\n",
               width, height, instances, s.bare.repetitions);
  std::fprintf(out, "  %-18s %10.3f  [%.3f, %.3f]\n", "bare rtcIntersect1", s.bare.median,
               s.bare.min, s.bare.max);
  std::fprintf(out, "  %-18s %10.3f  [%.3f, %.3f]\n", "renderer, packets", s.renderer.median,
               s.renderer.min, s.renderer.max);
  std::fprintf(out, "  %-18s %9.1f%%  [%.1f%%, %.1f%%]\n", "overhead", 100 * s.overhead.median,
               100 * s.overhead.min, 100 * s.overhead.max);
  std::fprintf(out, "  %-18s %10.3f  [%.3f, %.3f]  overhead %.1f%%\n", "renderer, 1 by 1",
               s.single.median, s.single.min, s.single.max, 100 * s.singleOverhead.median);
}

}  // namespace

nlohmann::ordered_json benchTraversal(const Scene& scene, const BenchOptions& options) {
  // Primary rays only: without lights the renderer traces no shadow rays, but still generates
  // the rays, records the hit, maps the normal and shades (ambient-free, so black).
  Scene primaryOnly = scene;
  primaryOnly.lights.clear();
  RenderSettings settings;
  settings.spp = 1;  // primary rays through pixel centres, as every figure of the section
  settings.threads = options.threads;
  if (options.quick) {
    settings.width = 256;
    settings.height = 256;
  }
  Renderer renderer(primaryOnly, settings);  // the default: packets
  settings.packets = false;
  Renderer single(primaryOnly, settings);
  const ShadingVariantInfo world = ShadingRegistry::builtIn().get("world");
  renderer.render(world);  // builds, and warms up
  single.render(world);
  EmbreeDevice device(options.threads);
  EmbreeScene bare(device, scene);
  const PinholeCamera camera(scene.camera, renderer.width(), renderer.height());
  const double rays = double(renderer.width()) * renderer.height();
  std::vector<float> depth;
  traceBarePrimaryRays(bare, camera, options.threads, 16, depth);  // warm-up
  // Alternate the two so that drift on a shared machine hits both alike.
  std::vector<double> bareRates, rendererRates, singleRates, ratios, singleRatios;
  const int repetitions = options.quick ? 3 : 7;
  for (int r = 0; r < repetitions; ++r) {
    const double b = rays / traceBarePrimaryRays(bare, camera, options.threads, 16, depth) / 1e6;
    const double before = renderer.stats().renderSeconds;
    renderer.render(world);
    const double f = rays / (renderer.stats().renderSeconds - before) / 1e6;
    const double beforeSingle = single.stats().renderSeconds;
    single.render(world);
    const double one = rays / (single.stats().renderSeconds - beforeSingle) / 1e6;
    bareRates.push_back(b);
    rendererRates.push_back(f);
    singleRates.push_back(one);
    ratios.push_back(b / f - 1.0);
    singleRatios.push_back(b / one - 1.0);
  }
  const Spread bareSpread = summarize(bareRates), rendererSpread = summarize(rendererRates);
  const Spread overhead = summarize(ratios);
  const Spread singleSpread = summarize(singleRates), singleOverhead = summarize(singleRatios);
  if (options.print)
    printTraversal(options.out, renderer.width(), renderer.height(), scene.instances.size(),
                   {bareSpread, rendererSpread, overhead, singleSpread, singleOverhead});
  return {{"width", renderer.width()},
          {"height", renderer.height()},
          {"instances", scene.instances.size()},
          {"bare_embree_mrays_per_second", bareSpread.median},
          {"renderer_mrays_per_second", rendererSpread.median},
          {"overhead", overhead.median},
          {"renderer_single_ray_mrays_per_second", singleSpread.median},
          {"single_ray_overhead", singleOverhead.median},
          {"spread",
           {{"bare", toJson(bareSpread)},
            {"renderer", toJson(rendererSpread)},
            {"overhead", toJson(overhead, false)},
            {"renderer_single_ray", toJson(singleSpread)}}}};
}

nlohmann::ordered_json benchThreads(const Scene& scene, const BenchOptions& options) {
  const int cores = std::max(2u, std::thread::hardware_concurrency());
  const ShadingVariantInfo world = ShadingRegistry::builtIn().get("world");
  auto makeSettings = [&](int threads) {
    RenderSettings s;
    s.spp = 1;
    s.threads = threads;
    s.width = options.quick ? 192 : 512;
    s.height = options.quick ? 192 : 512;
    return s;
  };
  Renderer one(scene, makeSettings(1)), all(scene, makeSettings(cores));
  one.render(world);
  all.render(world);
  std::vector<double> speedups, oneSeconds, allSeconds;
  for (int r = 0; r < (options.quick ? 3 : 5); ++r) {
    const double a = seconds([&] { one.render(world); });
    const double b = seconds([&] { all.render(world); });
    oneSeconds.push_back(a);
    allSeconds.push_back(b);
    speedups.push_back(a / b);
  }
  const Spread speedup = summarize(speedups);
  if (options.print)
    std::fprintf(
        options.out,
        "\nthreads (full render with shadows): %d threads are %.2fx as fast as 1  [%.2f, %.2f]\n",
        cores, speedup.median, speedup.min, speedup.max);
  return {{"threads", cores},
          {"seconds_1_thread", summarize(oneSeconds).median},
          {"seconds_n_threads", summarize(allSeconds).median},
          {"speedup", speedup.median},
          {"spread", toJson(speedup)}};
}

namespace {

// What one baked copy of the grid's mesh costs: its triangles in Embree plus the mesh arrays.
std::int64_t bakedMeshBytes(EmbreeDevice& device, GridTransform kind, int resolution) {
  const Scene baked = flattenScene(makeInstanceGrid(1, kind, 1, 24, resolution, resolution));
  std::int64_t bytes = 0;
  {
    EmbreeScene one(device, baked, EmbreeScene::Mode::kFlattened);
    bytes = one.embreeBytes();
  }
  const TriangleMesh& mesh = baked.prototypes[0].mesh;
  return bytes + static_cast<std::int64_t>(mesh.positions.size() * 12 + mesh.normals.size() * 12 +
                                           mesh.triangles.size() * 12);
}

// One row of the scaling table: `count` instances of `kind` at the grid's fixed view.
nlohmann::ordered_json scalingRow(EmbreeDevice& device, GridTransform kind, std::size_t count,
                                  int resolution, const BenchOptions& options) {
  const Scene scene = makeInstanceGrid(count, kind, 1, 24, resolution, resolution);
  const std::int64_t bakedBytes = bakedMeshBytes(device, kind, resolution);
  // Builds of millions take seconds each: fewer repetitions, no warm-up.
  const int buildReps = count >= 10000000 ? 1 : count >= 1000000 ? 3 : 5;
  std::unique_ptr<EmbreeScene> built;
  std::int64_t embreeBytes = 0;
  const Spread build = measureRepeated(count >= 1000000 ? 0 : 1, buildReps, [&] {
    built.reset();
    built = std::make_unique<EmbreeScene>(device, scene);
    embreeBytes = built->embreeBytes();
    return built->buildSeconds();
  });
  const PinholeCamera camera(scene.camera, resolution, resolution);
  std::vector<float> depth;
  const double rays = double(resolution) * resolution;
  const Spread rate = measureRepeated(1, options.quick ? 3 : 5, [&] {
    return rays / traceBarePrimaryRays(*built, camera, options.threads, 16, depth) / 1e6;
  });
  const double bytesPerInstance =
      double(embreeBytes + static_cast<std::int64_t>(instanceBytes(scene))) / double(count);
  const double flattenedBytes = double(bakedBytes) * double(count);
  if (options.print)
    std::fprintf(options.out, "  %-12s %9zu %10.4f %10.3f %8.3f %8.3f %12.1f %16.1f\n",
                 std::string(toString(kind)).c_str(), count, build.median, rate.median, rate.min,
                 rate.max, bytesPerInstance, flattenedBytes / 1e6);
  return {{"transform_class", toString(kind)},
          {"instances", count},
          {"build_seconds", build.median},
          {"mrays_per_second", rate.median},
          {"bytes_per_instance", bytesPerInstance},
          {"embree_bytes_per_instance", double(embreeBytes) / double(count)},
          {"flattened_bytes", flattenedBytes},
          {"flattened_bytes_computed", true},
          {"spread", {{"build_seconds", toJson(build)}, {"mrays_per_second", toJson(rate)}}}};
}

// Whether some row has each of `counts` instances.
bool holdsCounts(const nlohmann::ordered_json& rows, const std::vector<std::size_t>& counts) {
  return std::all_of(counts.begin(), counts.end(), [&](std::size_t count) {
    return std::any_of(rows.begin(), rows.end(),
                       [&](const auto& row) { return row["instances"] == count; });
  });
}

}  // namespace

std::vector<std::size_t> scalingCounts(const BenchOptions& options) {
  if (!options.scalingCounts.empty()) return options.scalingCounts;
  return options.quick ? std::vector<std::size_t>{1, 100, 10000}
                       : std::vector<std::size_t>{1, 100, 10000, 1000000, 10000000};
}

nlohmann::ordered_json benchScalingRatios(const nlohmann::ordered_json& rows,
                                          const BenchOptions& options) {
  const std::size_t high = options.quick ? 10000 : 1000000, low = high / 100;
  nlohmann::ordered_json ratios = nlohmann::ordered_json::array();
  if (!holdsCounts(rows, {low, high})) {
    if (options.print)
      std::fprintf(options.out, "  no ratios: they need rows of both %zu and %zu instances\n", low,
                   high);
    return ratios;
  }
  if (options.print) std::fprintf(options.out, "  Mrays/s at %zu instances over %zu:", high, low);
  for (GridTransform kind : kGridTransforms) {
    Spread at[2];
    for (const auto& row : rows)
      if (row["transform_class"] == toString(kind))
        for (int i = 0; i < 2; ++i)
          if (row["instances"] == (i ? high : low)) {
            const auto& spread = row["spread"]["mrays_per_second"];
            at[i] = {spread["median"], spread["min"], spread["max"], spread["repetitions"]};
          }
    // The range pairs the extremes: slowest high over fastest low, and the other way round.
    const double ratio = at[1].median / at[0].median;
    ratios.push_back({{"transform_class", toString(kind)},
                      {"low_instances", low},
                      {"high_instances", high},
                      {"mrays_ratio", ratio},
                      {"range", {at[1].min / at[0].max, at[1].max / at[0].min}}});
    if (options.print)
      std::fprintf(options.out, " %s %.2f", std::string(toString(kind)).c_str(), ratio);
  }
  if (options.print) std::fprintf(options.out, "\n");
  return ratios;
}

nlohmann::ordered_json benchScaling(const BenchOptions& options) {
  const std::vector<std::size_t> counts = scalingCounts(options);
  const int resolution = options.quick ? 128 : 512;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  if (options.print)
    std::fprintf(options.out,
                 "\nscaling (sphere of 528 triangles per instance, the grid at the same view at "
                 "every count, %dx%d; build s and Mrays/s are medians, [min, max] of Mrays/s)\n"
                 "  %-12s %9s %10s %10s %8s %8s %12s %16s\n",
                 resolution, resolution, "class", "instances", "build s", "Mrays/s", "min", "max",
                 "B/instance", "flattened MB");
  EmbreeDevice device(options.threads);
  for (GridTransform kind : kGridTransforms)
    for (std::size_t count : counts)
      rows.push_back(scalingRow(device, kind, count, resolution, options));
  return rows;
}

}  // namespace covariant
