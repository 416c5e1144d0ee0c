#include "cycles_blender.h"

#include <covariant/bench/gltf_grid.h>

#include <OpenImageIO/imageio.h>
#include <fstream>
#include <sstream>

#include "child_process.h"
#include "cycles_import_py.h"

namespace covariant {

namespace {

namespace fs = std::filesystem;

// Run by `blender -b --factory-startup --python SCRIPT -- GLTF RECORDS EXR_PREFIX SPP WIDTH HEIGHT
// THREADS SKY_R SKY_G SKY_B BOUNCES...`: the file imported as blender/cycles_import.py does
// (kCyclesImportPy: glTF's light units, lights of zero size), the records' instances of the file's
// first sphere added by geometry nodes (RECORDS "-": none), a uniform world of the sky's radiance,
// then one render per BOUNCES on the CPU with the renderer's settings, each written as
// EXR_PREFIX-BOUNCES.exr with Cycles' own timings in its metadata. Blender's start-up and the
// import are outside Cycles' render time. Every bounce limit (total and per kind) is BOUNCES, as
// covariant's one limit; what Cycles does to trade accuracy for speed is off: no clamping, no
// glossy filter, caustics kept, every light sample traced (light sampling threshold 0; Blender 3.4
// has no light tree), no path guiding, no fast GI, no adaptive sampling, no denoiser.
constexpr const char* kCyclesRenderPy = R"py(
import sys
args = sys.argv[sys.argv.index("--") + 1:]
gltf, records, prefix, spp, width, height, threads = args[:7]
sky, bounce_counts = [float(c) for c in args[7:10]], [int(b) for b in args[10:]]
scene = import_gltf_for_cycles(gltf)
if records != "-":
    add_factored_instances(records, next(o for o in scene.objects if o.type == "MESH"
                                         and o.data.materials[0].name != "ground"))
scene.world = bpy.data.worlds.new("sky")
scene.world.use_nodes = True
background = scene.world.node_tree.nodes["Background"]
background.inputs["Color"].default_value = sky + [1.0]
background.inputs["Strength"].default_value = 1.0
render = scene.render
render.engine = "CYCLES"
render.resolution_x, render.resolution_y = int(width), int(height)
render.resolution_percentage = 100
render.threads_mode = "FIXED" if int(threads) > 0 else "AUTO"
render.threads = max(1, int(threads))
render.image_settings.file_format = "OPEN_EXR"
render.use_file_extension = False
scene.view_settings.view_transform = "Standard"
scene.view_layers[0].cycles.use_denoising = False
cycles = scene.cycles
cycles.device = "CPU"
cycles.samples = int(spp)
cycles.use_adaptive_sampling = False
cycles.use_denoising = False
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
for bounces in bounce_counts:
    for limit in ("max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces",
                  "volume_bounces", "transparent_max_bounces"):
        setattr(cycles, limit, bounces)
    render.filepath = f"{prefix}-{bounces}.exr"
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

// Cycles' render and synchronisation times, from the metadata Cycles writes into the image (or
// negative numbers).
void readCyclesTimes(const fs::path& exr, double& render, double& sync) {
  render = sync = -1.0;
  auto input = OIIO::ImageInput::open(exr.string());
  if (!input) return;
  const OIIO::ImageSpec& spec = input->spec();
  for (const OIIO::ParamValue& p : spec.extra_attribs) {
    const std::string name = p.name().string();
    auto endsWith = [&](const std::string& tail) {
      return name.size() > tail.size() && name.compare(0, 7, "cycles.") == 0 &&
             name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
    };
    if (endsWith(".render_time")) render = blenderSeconds(p.get_string());
    if (endsWith(".synchronization_time")) sync = blenderSeconds(p.get_string());
  }
}

fs::path exrOf(const CyclesJob& job, int bounces) {
  return job.folder / ("cycles-" + std::to_string(bounces) + ".exr");
}

std::vector<std::string> blenderArguments(const CyclesJob& job) {
  std::vector<std::string> argv = {
      // A bound on a run, so that a Blender that stalls cannot hang the bench.
      "timeout",
      "3600",
      job.blender,
      "-b",
      "--factory-startup",
      "--python-exit-code",
      "1",
      "--python",
      job.script.string(),
      "--",
      job.gltf.string(),
      job.records.empty() ? "-" : job.records.string(),
      (job.folder / "cycles").string(),
      std::to_string(job.spp),
      std::to_string(job.size),
      std::to_string(job.size),
      std::to_string(job.threads)};
  for (int c = 0; c < 3; ++c) argv.push_back(std::to_string(kGridSkyRadiance[c]));
  for (int bounces : job.bounces) argv.push_back(std::to_string(bounces));
  return argv;
}

}  // namespace

void writeCyclesScript(const CyclesJob& job) {
  std::ofstream(job.script) << kCyclesImportPy << kCyclesRenderPy;
}

CyclesRun runCycles(const CyclesJob& job) {
  std::error_code ignored;
  for (int bounces : job.bounces) fs::remove(exrOf(job, bounces), ignored);
  const ChildRun child = runChild(blenderArguments(job), job.folder / "blender.log");
  CyclesRun run;
  if (!child.exitedWithZero) return run;
  run.peakRssBytes = child.peakRssBytes;
  for (int bounces : job.bounces) {
    double render, sync;
    readCyclesTimes(exrOf(job, bounces), render, sync);
    if (render <= 0.0) return CyclesRun{};
    if (run.renderSeconds.empty()) run.syncSeconds = sync;
    run.renderSeconds.push_back(render);
  }
  return run;
}

std::string blenderVersion(const std::string& blender) {
  std::string output;
  if (blender.empty() || !runCapturing("'" + blender + "' --version", output)) return "";
  const std::string line = output.substr(0, output.find('\n'));
  return line.rfind("Blender ", 0) == 0 ? line : "";
}

std::string lastBlenderLogLine(const CyclesJob& job) {
  std::ifstream file(job.folder / "blender.log");
  std::string last;
  for (std::string line; std::getline(file, line);)
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last;
}

}  // namespace covariant
