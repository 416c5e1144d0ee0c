// The optional `cycles` section: Blender's Cycles (CPU) against the renderer, both rendering the
// same anisotropic grid over a ground under a sun and a sky, with the same image size, samples,
// threads and bounces, alternated; direct light and path traced.

#include <covariant/bench/gltf_grid.h>
#include <covariant/bench/harness.h>
#include <covariant/bench/sections.h>
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/report/run_stats.h>
#include <covariant/scenes/instance_grid.h>
#include <covariant/scenes/scene_file.h>
#include <covariant/util/format_bytes.h>

#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include "child_process.h"
#include "cycles_blender.h"

namespace covariant {

namespace {

namespace fs = std::filesystem;

// A folder removed with what it holds when the section ends, however it ends.
struct RemovedOnExit {
  fs::path folder;
  ~RemovedOnExit() {
    std::error_code ignored;
    fs::remove_all(folder, ignored);
  }
};

// A scene of the section: the grid of `instances`, as glTF nodes that Blender's importer makes an
// object each of, or (geometryNodes) as records that Blender instances with geometry nodes, the
// file holding the first instance only.
struct CyclesScene {
  std::size_t instances;
  bool geometryNodes;
  int repetitions;
};

// One row of a scene: covariant's integrator and its bounce limit, Cycles' every bounce limit.
struct LightRow {
  Integrator integrator;
  int bounces;
};

// The path-traced rows' bounces: Cycles' default diffuse and glossy limit (its total is 12).
constexpr int kPathRowBounces = 4;

struct CyclesSizes {
  std::vector<CyclesScene> scenes;
  int size, spp;
  std::vector<LightRow> integrators;
};

CyclesSizes cyclesSizes(const BenchOptions& options) {
  const std::vector<LightRow> integrators = {{Integrator::kDirect, 0},
                                             {Integrator::kPath, kPathRowBounces}};
  if (options.quick) return {{{1000, false, 2}, {1000, true, 1}}, 128, 4, integrators};
  return {{{10000, false, 3}, {1000000, true, 3}}, 1024, 4, integrators};
}

const char* routeName(const CyclesScene& scene) {
  return scene.geometryNodes ? "geometry nodes" : "glTF nodes";
}

// The file as covariant renders it: with the sky Cycles gets as its world (a uniform environment
// light), and the instances Blender adds from the records.
Scene covariantScene(const CyclesJob& job, const CyclesScene& s) {
  Scene scene = loadAnyScene(job.gltf.string());
  Light sky;
  sky.type = LightType::kEnvironment;
  sky.color = kGridSkyRadiance;
  scene.lights.push_back(sky);
  if (!s.geometryNodes) return scene;
  const Scene grid = makeInstanceGrid(s.instances, GridTransform::kAnisotropic, 1, 24);
  const Instance first = scene.instances.back();  // the file's one sphere, after the ground
  scene.instances.reserve(scene.instances.size() + grid.instances.size() - 1);
  for (std::size_t k = 1; k < grid.instances.size(); ++k) {
    scene.instances.push_back(first);
    scene.instances.back().worldFromObject = grid.instances[k].worldFromObject;
    scene.instances.back().element = Instance::kNoElement;
  }
  return scene;
}

RenderSettings covariantSettings(const CyclesSizes& s, const BenchOptions& options,
                                 const LightRow& row) {
  RenderSettings settings;
  settings.integrator = row.integrator;
  settings.maxBounces = row.bounces;
  settings.width = settings.height = s.size;
  settings.spp = s.spp;
  settings.threads = options.threads;
  return settings;
}

// One render by a renderer of its own, as Cycles renders once per process: its time without the
// build, which `build` gets.
double covariantSeconds(const Scene& scene, const RenderSettings& settings, double& build) {
  Renderer renderer(scene, settings);
  renderer.render(ShadingRegistry::builtIn().get("world"));
  build = renderer.stats().buildSeconds;
  return renderer.stats().renderSeconds;
}

double megasamples(const CyclesSizes& s, double seconds) {
  return double(s.size) * s.size * s.spp / seconds / 1e6;
}

int threadCount(const BenchOptions& options) {
  return options.threads > 0 ? options.threads : int(std::thread::hardware_concurrency());
}

struct Row {
  std::vector<double> theirs, ours, ratios;  // Msamples/s, Cycles' time over ours
};

struct Alternation {
  std::vector<Row> rows;              // per integrator
  std::vector<double> syncs, builds;  // seconds
  std::uint64_t blenderRss = 0;
};

// Cycles and the renderer in turn, so that drift on a shared machine hits both alike; stops at
// the first Cycles run that gives no time.
Alternation alternate(const CyclesJob& job, const Scene& scene, const CyclesSizes& s,
                      const CyclesScene& c, const BenchOptions& options) {
  Alternation a;
  a.rows.resize(s.integrators.size());
  for (int r = 0; r < c.repetitions; ++r) {
    const CyclesRun cycles = runCycles(job);
    if (cycles.renderSeconds.empty()) break;
    for (std::size_t i = 0; i < s.integrators.size(); ++i) {
      double build = 0.0;
      const double seconds =
          covariantSeconds(scene, covariantSettings(s, options, s.integrators[i]), build);
      a.rows[i].theirs.push_back(megasamples(s, cycles.renderSeconds[i]));
      a.rows[i].ours.push_back(megasamples(s, seconds));
      a.rows[i].ratios.push_back(cycles.renderSeconds[i] / seconds);
      a.builds.push_back(build);
    }
    a.syncs.push_back(cycles.syncSeconds);
    a.blenderRss = std::max(a.blenderRss, cycles.peakRssBytes);
  }
  return a;
}

void printScene(const BenchOptions& options, const CyclesSizes& s, const CyclesScene& c,
                const Alternation& a) {
  std::fprintf(options.out,
               "\ncycles (%zu anisotropic instances as %s, a ground, sun and sky, %dx%d, %d spp, "
               "%d threads; Msamples/s median [min, max] of %zu)\n",
               c.instances, routeName(c), s.size, s.size, s.spp, threadCount(options),
               a.syncs.size());
  for (std::size_t i = 0; i < s.integrators.size(); ++i) {
    const Spread theirs = summarize(a.rows[i].theirs), ours = summarize(a.rows[i].ours),
                 ratio = summarize(a.rows[i].ratios);
    std::fprintf(options.out,
                 "  %s, %d bounces\n    %-18s %10.3f  [%.3f, %.3f]\n"
                 "    %-18s %10.3f  [%.3f, %.3f]\n    %-18s %10.2fx [%.2f, %.2f]\n",
                 toString(s.integrators[i].integrator).data(), s.integrators[i].bounces, "Cycles",
                 theirs.median, theirs.min, theirs.max, "covariant", ours.median, ours.min,
                 ours.max, "covariant/Cycles", ratio.median, ratio.min, ratio.max);
  }
  std::fprintf(options.out, "  peak resident set: Blender %s, covariant %s\n",
               formatBytes(a.blenderRss).c_str(),
               formatBytes(std::uint64_t(peakRssBytes())).c_str());
}

nlohmann::ordered_json sceneJson(const CyclesSizes& s, const CyclesScene& c, const Alternation& a) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < s.integrators.size(); ++i) {
    const Spread theirs = summarize(a.rows[i].theirs), ours = summarize(a.rows[i].ours),
                 ratio = summarize(a.rows[i].ratios);
    rows.push_back({{"integrator", toString(s.integrators[i].integrator)},
                    {"max_bounces", s.integrators[i].bounces},
                    {"cycles_msamples_per_second", theirs.median},
                    {"covariant_msamples_per_second", ours.median},
                    {"ratio", ratio.median},
                    {"spread",
                     {{"cycles", toJson(theirs)},
                      {"covariant", toJson(ours)},
                      {"ratio", toJson(ratio, false)}}}});
  }
  return {{"instances", c.instances},
          {"route", routeName(c)},
          {"cycles_synchronization_seconds", summarize(a.syncs).median},
          {"covariant_build_seconds", summarize(a.builds).median},
          {"blender_peak_rss_bytes", a.blenderRss},
          {"covariant_peak_rss_bytes", peakRssBytes()},
          {"rows", rows}};
}

// One scene written, rendered by both in turn and reported; {"skipped": why} when Blender gave no
// time.
nlohmann::ordered_json runScene(CyclesJob job, const CyclesSizes& s, const CyclesScene& c,
                                const BenchOptions& options) {
  job.records = c.geometryNodes ? job.folder / "grid.records" : fs::path();
  writeAnisotropicGridGltf(c.instances, s.size, s.size, job.gltf, c.geometryNodes ? 1 : SIZE_MAX);
  if (c.geometryNodes) writeAnisotropicGridRecords(c.instances, 1, job.records);
  const Scene scene = covariantScene(job, c);
  const Alternation a = alternate(job, scene, s, c, options);
  if (a.syncs.empty())
    return {{"instances", c.instances},
            {"route", routeName(c)},
            {"skipped", "gave no render time (the last line of its output: \"" +
                            lastBlenderLogLine(job) + "\")"}};
  if (options.print) printScene(options, s, c, a);
  return sceneJson(s, c, a);
}

nlohmann::ordered_json skipped(const BenchOptions& options, const std::string& why) {
  if (options.print) std::fprintf(options.out, "\ncycles: skipped, %s\n", why.c_str());
  return {{"skipped", why}};
}

}  // namespace

nlohmann::ordered_json benchCycles(const BenchOptions& options) {
  CyclesJob job;
  job.blender = programOnPath("blender");
  const std::string version = blenderVersion(job.blender);
  if (version.empty())
    return skipped(options, "Blender is not installed (apt-get install blender)");
  const CyclesSizes s = cyclesSizes(options);
  job.folder = fs::temp_directory_path() / ("covariant-cycles-" + std::to_string(::getpid()));
  fs::create_directories(job.folder);
  const RemovedOnExit scratch{job.folder};
  job.script = job.folder / "render.py";
  job.gltf = job.folder / "grid.gltf";
  job.spp = s.spp, job.size = s.size, job.threads = options.threads;
  for (const LightRow& row : s.integrators) job.bounces.push_back(row.bounces);
  writeCyclesScript(job);

  nlohmann::ordered_json scenes = nlohmann::ordered_json::array();
  std::string failure;  // the first scene's that failed
  for (const CyclesScene& c : s.scenes) {
    scenes.push_back(runScene(job, s, c, options));
    if (!scenes.back().contains("skipped")) continue;
    const std::string why = version + " " + scenes.back()["skipped"].get<std::string>();
    scenes.back()["skipped"] = why;
    if (failure.empty()) failure = why;
    if (options.print)
      std::fprintf(options.out, "\ncycles, %zu instances as %s: skipped, %s\n", c.instances,
                   routeName(c), why.c_str());
  }
  const bool none = std::all_of(scenes.begin(), scenes.end(),
                                [](const auto& scene) { return scene.contains("skipped"); });
  if (none) return skipped(options, failure);
  return {{"blender", version},
          {"width", s.size},
          {"height", s.size},
          {"spp", s.spp},
          {"threads", threadCount(options)},
          {"scenes", scenes}};
}

}  // namespace covariant
