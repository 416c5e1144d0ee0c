// The optional `cycles` section: Blender's Cycles (CPU) against the renderer, both rendering the
// same glTF file of the anisotropic grid with the same image size, samples, threads and direct
// light only, alternated.

#include <covariant/bench/gltf_grid.h>
#include <covariant/bench/harness.h>
#include <covariant/bench/sections.h>
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/report/run_stats.h>
#include <covariant/scenes/scene_file.h>
#include <covariant/util/format_bytes.h>

#include <OpenImageIO/imageio.h>
#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "child_process.h"
#include "cycles_import_py.h"

namespace covariant {

namespace {

namespace fs = std::filesystem;

// Run by `blender -b --factory-startup --python SCRIPT -- GLTF EXR SPP WIDTH HEIGHT THREADS
// BOUNCES SKY_R SKY_G SKY_B`: the file imported as blender/cycles_import.py does (kCyclesImportPy:
// glTF's light units, lights of zero size), a uniform world of the sky's radiance, Cycles on the
// CPU with the renderer's settings, and the image written with Cycles' own timings in its
// metadata. Blender's start-up and the import are outside Cycles' render time. Every bounce limit
// (total and per kind) is BOUNCES, as covariant's one limit; what Cycles does to trade accuracy
// for speed is off: no clamping, no glossy filter, caustics kept, every light sample traced (light
// sampling threshold 0), no path guiding, no fast GI, no adaptive sampling, no denoiser.
constexpr const char* kCyclesRenderPy = R"py(
import sys
gltf, exr, spp, width, height, threads, bounces, *sky = sys.argv[sys.argv.index("--") + 1:]
scene = import_gltf_for_cycles(gltf)
scene.world = bpy.data.worlds.new("sky")
scene.world.use_nodes = True
background = scene.world.node_tree.nodes["Background"]
background.inputs["Color"].default_value = [float(c) for c in sky] + [1.0]
background.inputs["Strength"].default_value = 1.0
render = scene.render
render.engine = "CYCLES"
render.resolution_x, render.resolution_y = int(width), int(height)
render.resolution_percentage = 100
render.threads_mode = "FIXED" if int(threads) > 0 else "AUTO"
render.threads = max(1, int(threads))
render.image_settings.file_format = "OPEN_EXR"
render.use_file_extension = False
render.filepath = exr
scene.view_settings.view_transform = "Standard"
scene.view_layers[0].cycles.use_denoising = False
cycles = scene.cycles
cycles.device = "CPU"
cycles.samples = int(spp)
cycles.use_adaptive_sampling = False
cycles.use_denoising = False
for limit in ("max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces",
              "volume_bounces", "transparent_max_bounces"):
    setattr(cycles, limit, int(bounces))  # 0: direct light only
cycles.min_light_bounces = cycles.min_transparent_bounces = 0
cycles.caustics_reflective = cycles.caustics_refractive = True
cycles.blur_glossy = 0.0
cycles.sample_clamp_direct = cycles.sample_clamp_indirect = 0.0
cycles.light_sampling_threshold = 0.0
cycles.use_guiding = False
cycles.use_fast_gi = False
cycles.pixel_filter_type = "BOX"
cycles.seed = 0
cycles.use_animated_seed = False
bpy.ops.render.render(write_still=True)
)py";

// Blender's "MM:SS.cc" or "HH:MM:SS.cc" in seconds, or a negative number.
double blenderSeconds(const std::string& text) {
  double seconds = 0.0;
  std::istringstream fields(text);
  std::string field;
  int count = 0;
  while (std::getline(fields, field, ':')) {
    try {
      seconds = 60.0 * seconds + std::stod(field);
    } catch (const std::exception&) {
      return -1.0;
    }
    ++count;
  }
  return count >= 2 ? seconds : -1.0;
}

struct CyclesRun {
  double renderSeconds = -1.0, syncSeconds = -1.0;
  std::uint64_t peakRssBytes = 0;
};

// Cycles' render and synchronisation times, from the metadata Cycles writes into the image.
void readCyclesTimes(const fs::path& exr, CyclesRun& run) {
  auto input = OIIO::ImageInput::open(exr.string());
  if (!input) return;
  const OIIO::ImageSpec& spec = input->spec();
  for (const OIIO::ParamValue& p : spec.extra_attribs) {
    const std::string name = p.name().string();
    auto endsWith = [&](const std::string& tail) {
      return name.size() > tail.size() && name.compare(0, 7, "cycles.") == 0 &&
             name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
    };
    if (endsWith(".render_time")) run.renderSeconds = blenderSeconds(p.get_string());
    if (endsWith(".synchronization_time")) run.syncSeconds = blenderSeconds(p.get_string());
  }
}

struct CyclesJob {
  std::string blender;
  fs::path folder, script, gltf;
  int spp, size, threads, bounces;
};

CyclesRun runCycles(const CyclesJob& job) {
  const fs::path exr = job.folder / "cycles.exr";
  std::error_code ignored;
  fs::remove(exr, ignored);
  // A bound on a run, so that a Blender that stalls cannot hang the bench.
  const ChildRun child = runChild({"timeout",
                                   "1800",
                                   job.blender,
                                   "-b",
                                   "--factory-startup",
                                   "--python-exit-code",
                                   "1",
                                   "--python",
                                   job.script.string(),
                                   "--",
                                   job.gltf.string(),
                                   exr.string(),
                                   std::to_string(job.spp),
                                   std::to_string(job.size),
                                   std::to_string(job.size),
                                   std::to_string(job.threads),
                                   std::to_string(job.bounces),
                                   std::to_string(kGridSkyRadiance.r),
                                   std::to_string(kGridSkyRadiance.g),
                                   std::to_string(kGridSkyRadiance.b)},
                                  job.folder / "blender.log");
  CyclesRun run;
  if (!child.exitedWithZero) return run;
  run.peakRssBytes = child.peakRssBytes;
  readCyclesTimes(exr, run);
  return run;
}

// A folder removed with what it holds when the section ends, however it ends.
struct RemovedOnExit {
  fs::path folder;
  ~RemovedOnExit() {
    std::error_code ignored;
    fs::remove_all(folder, ignored);
  }
};

// The last line of Blender's output that is not blank, for a failure's reason.
std::string lastLogLine(const fs::path& log) {
  std::ifstream file(log);
  std::string last;
  for (std::string line; std::getline(file, line);)
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last;
}

// One render's seconds (the build excluded: the renderer builds on its first render).
double covariantSeconds(Renderer& renderer) {
  const double before = renderer.stats().renderSeconds;
  renderer.render(ShadingRegistry::builtIn().get("world"));
  return renderer.stats().renderSeconds - before;
}

// The file as covariant renders it: with the sky Cycles gets as its world, as a uniform
// environment light.
Scene loadWithSky(const fs::path& gltf) {
  Scene scene = loadAnyScene(gltf.string());
  Light sky;
  sky.type = LightType::kEnvironment;
  sky.color = kGridSkyRadiance;
  scene.lights.push_back(sky);
  return scene;
}

nlohmann::ordered_json skipped(const BenchOptions& options, const std::string& why) {
  if (options.print) std::fprintf(options.out, "\ncycles: skipped, %s\n", why.c_str());
  return {{"skipped", why}};
}

}  // namespace

namespace {

// The sizes of a run: 10,000 instances at 1024x1024 (1,000 at 128x128 with --quick).
struct CyclesSizes {
  std::size_t instances;
  int size, spp, repetitions;
};

CyclesSizes cyclesSizes(const BenchOptions& options) {
  return options.quick ? CyclesSizes{1000, 128, 4, 2} : CyclesSizes{10000, 1024, 4, 3};
}

// Blender on the PATH and its version line ("Blender 3.4.1"), or empty.
std::string blenderVersion(const std::string& blender) {
  std::string output;
  if (blender.empty() || !runCapturing("'" + blender + "' --version", output)) return "";
  const std::string line = output.substr(0, output.find('\n'));
  return line.rfind("Blender ", 0) == 0 ? line : "";
}

double megasamples(const CyclesSizes& s, double seconds) {
  return double(s.size) * s.size * s.spp / seconds / 1e6;
}

int threadCount(const BenchOptions& options) {
  return options.threads > 0 ? options.threads : int(std::thread::hardware_concurrency());
}

void printCycles(const BenchOptions& options, const CyclesSizes& s, const Spread& cycles,
                 const Spread& ours, const Spread& ratio, std::uint64_t blenderRss) {
  const int threads = threadCount(options);
  std::fprintf(options.out,
               "\ncycles (%zu anisotropic instances, glTF, %dx%d, %d spp, direct light, %d "
               "threads; Msamples/s median [min, max] of %d)\n"
               "  %-18s %10.3f  [%.3f, %.3f]\n  %-18s %10.3f  [%.3f, %.3f]\n"
               "  %-18s %10.2fx [%.2f, %.2f]\n"
               "  peak resident set: Blender %s, covariant %s\n",
               s.instances, s.size, s.size, s.spp, threads, ratio.repetitions, "Cycles",
               cycles.median, cycles.min, cycles.max, "covariant", ours.median, ours.min, ours.max,
               "covariant/Cycles", ratio.median, ratio.min, ratio.max,
               formatBytes(blenderRss).c_str(), formatBytes(std::uint64_t(peakRssBytes())).c_str());
}

struct Alternation {
  std::vector<double> theirs, ours, ratios, syncs;  // Msamples/s, Cycles' time over ours, seconds
  std::uint64_t blenderRss = 0;
};

// Cycles and the renderer in turn, so that drift on a shared machine hits both alike; stops at
// the first Cycles run that gives no time.
Alternation alternate(const CyclesJob& job, Renderer& renderer, const CyclesSizes& s) {
  Alternation a;
  for (int r = 0; r < s.repetitions; ++r) {
    const CyclesRun cycles = runCycles(job);
    if (cycles.renderSeconds <= 0.0) break;
    const double seconds = covariantSeconds(renderer);
    a.theirs.push_back(megasamples(s, cycles.renderSeconds));
    a.ours.push_back(megasamples(s, seconds));
    a.ratios.push_back(cycles.renderSeconds / seconds);
    a.syncs.push_back(cycles.syncSeconds);
    a.blenderRss = std::max(a.blenderRss, cycles.peakRssBytes);
  }
  return a;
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
  std::ofstream(job.script) << kCyclesImportPy << kCyclesRenderPy;
  writeAnisotropicGridGltf(s.instances, s.size, s.size, job.gltf);
  job.spp = s.spp, job.size = s.size, job.threads = options.threads, job.bounces = 0;

  RenderSettings settings;
  settings.width = settings.height = s.size;
  settings.spp = s.spp;
  settings.threads = options.threads;
  Renderer renderer(loadWithSky(job.gltf), settings);
  covariantSeconds(renderer);  // builds, and warms up
  const Alternation a = alternate(job, renderer, s);
  if (a.theirs.empty())
    return skipped(options, version + " gave no render time (the last line of its output: \"" +
                                lastLogLine(job.folder / "blender.log") + "\")");
  const Spread cycles = summarize(a.theirs), ours = summarize(a.ours), ratio = summarize(a.ratios);
  if (options.print) printCycles(options, s, cycles, ours, ratio, a.blenderRss);
  return {
      {"blender", version},
      {"instances", s.instances},
      {"width", s.size},
      {"height", s.size},
      {"spp", s.spp},
      {"max_bounces", 0},
      {"threads", threadCount(options)},
      {"cycles_msamples_per_second", cycles.median},
      {"covariant_msamples_per_second", ours.median},
      {"ratio", ratio.median},
      {"cycles_synchronization_seconds", summarize(a.syncs).median},
      {"covariant_build_seconds", renderer.stats().buildSeconds},
      {"blender_peak_rss_bytes", a.blenderRss},
      {"covariant_peak_rss_bytes", peakRssBytes()},
      {"spread",
       {{"cycles", toJson(cycles)}, {"covariant", toJson(ours)}, {"ratio", toJson(ratio, false)}}}};
}

}  // namespace covariant
