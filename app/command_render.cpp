#include <covariant/renderer/aov_pictures.h>
#include <covariant/renderer/cull_filter.h>
#include <covariant/renderer/image_output.h>
#include <covariant/renderer/render_limits.h>
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/setting_error.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/report/render_run.h>
#include <covariant/util/input_error.h>
#include <covariant/util/nearest_name.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <regex>
#include <string>
#include <system_error>

#include <covariant/cluster/cluster.h>
#include "commands.h"
#include "common_options.h"
#include "interrupt.h"
#include "option_value.h"
#include "progress_bar.h"
#include "resolution_option.h"

namespace covariant {

namespace {

struct RenderOptions {
  std::string scene;
  int gltfScene = -1;
  std::string output;
  int spp = kDefaultSamplesPerPixel;
  int threads = 0;
  std::string resolution;
  std::string shading = "world";
  std::string aov;
  std::string cull;  // empty: no culling
  std::string stats;
  std::uint64_t seed = 0;
  double exposure = 0.0;
  std::string toneMap;  // empty: the output format's default
  bool oneSided = false;
  bool quiet = false;
  double noiseThreshold = 0.0;
  int minSpp = 0;
  double timeLimit = 0.0;
  bool timeLimitGiven = false;
  // Path tracing by default: a user who asks for a picture wants its indirect light too.
  std::string integrator = "path";
  int maxBounces = kDefaultMaxBounces;
};

// Checked before the work starts, like every other option.
DisplayMapping displayMapping(const RenderOptions& options) {
  DisplayMapping mapping;
  if (!std::isfinite(options.exposure) || std::abs(options.exposure) > 64.0)
    throw InputError("--exposure", "exposure must be a number of stops between -64 and 64");
  mapping.exposure = options.exposure;
  if (options.toneMap.empty()) return mapping;
  mapping.toneMap = parseToneMap(options.toneMap);
  if (!mapping.toneMap)
    throw InputError("--tonemap",
                     "unknown tone map '" + options.toneMap + "' (" + toneMapNames() + ")");
  return mapping;
}

std::vector<std::string> variantNames(const ShadingRegistry& registry) {
  std::vector<std::string> names;
  for (const ShadingVariantInfo& info : registry.all()) names.push_back(info.name);
  return names;
}

std::vector<std::string> spaceNames() {
  std::vector<std::string> names;
  for (CullSpace space : kAllCullSpaces) names.emplace_back(toString(space));
  return names;
}

// The image's path: -o, else the scene's name with .png in the current folder. A folder is
// refused with a name in it to use instead.
std::string outputPath(const RenderOptions& options) {
  const std::string image = std::filesystem::path(options.scene).stem().string() + ".png";
  if (options.output.empty()) return image;
  std::error_code ec;
  if (options.output.back() == '/' || std::filesystem::is_directory(options.output, ec))
    throw InputError("-o", "'" + options.output +
                               "' names a folder; name the image file in it, e.g. -o " +
                               (std::filesystem::path(options.output) / image).string());
  return options.output;
}

namespace {

// The adaptive sampling options into `settings`, and with them the settings already there
// (--max-bounces), checked by the renderer's rules under the
// options' names.
void checkNoiseOptions(const RenderOptions& options, RenderSettings& settings) {
  if (options.timeLimitGiven && !(options.timeLimit > 0.0))  // 0 would mean none: say so
    throw InputError("--time-limit", "the time limit must be a number of seconds above 0");
  settings.noiseThreshold = options.noiseThreshold;
  settings.minSamples = options.minSpp;
  settings.timeLimit = options.timeLimit;
  try {
    checkRenderSettings(settings);
  } catch (const SettingError& e) {
    const std::string message = std::string(e.what()).substr(e.location().size() + 2);
    for (const auto& [member, option] : {std::pair{"noiseThreshold", "--noise-threshold"},
                                         {"minSamples", "--min-spp"},
                                         {"maxBounces", "--max-bounces"},
                                         {"timeLimit", "--time-limit"}})
      if (e.setting() == member) throw InputError(option, message);
    throw;
  }
}

const ShadingVariantInfo& variantOf(const ShadingRegistry& registry, const std::string& name) {
  const ShadingVariantInfo* variant = registry.find(name);
  if (!variant)
    throw InputError("--shading",
                     "unknown variant '" + name + "' " + nameHint(name, variantNames(registry)));
  return *variant;
}

// The renderer's settings from the options, each checked under its flag's name.
RenderSettings renderSettingsOf(const RenderOptions& options) {
  RenderSettings settings;
  settings.spp = options.spp;
  settings.threads = options.threads;
  settings.seed = options.seed;
  settings.twoSided = !options.oneSided;
  settings.aovs = parseOptionValue("--aov", [&] { return parseAovList(options.aov); });
  if (!options.cull.empty()) {
    const auto space = parseCullSpace(options.cull);
    if (!space)
      throw InputError(
          "--cull", "unknown space '" + options.cull + "' " + nameHint(options.cull, spaceNames()));
    settings.primaryFilter = backFaceCullingFilter(*space);
  }
  if (!options.resolution.empty())
    parseResolution(options.resolution, settings.width, settings.height);
  settings.integrator = *parseIntegrator(options.integrator);  // checked by its option
  settings.maxBounces = options.maxBounces;
  checkNoiseOptions(options, settings);
  return settings;
}

}  // namespace

int runRender(const RenderOptions& options, Cluster& cluster) {
  const ShadingRegistry registry = ShadingRegistry::builtIn();
  const ShadingVariantInfo& variant = variantOf(registry, options.shading);
  checkSamplesPerPixel(options.spp);
  checkThreadCount(options.threads);
  RenderRunOptions run;
  run.mapping = displayMapping(options);
  run.settings = renderSettingsOf(options);
  if (cluster.distributed() && run.settings.timeLimit > 0.0)
    throw InputError("--time-limit",
                     "a time limit needs a single process: under mpirun each process would run "
                     "out of time in a different round");
  installInterruptHandler(cluster.distributed());
  run.settings.cancel = &interruptRequested();  // Ctrl-C: exit 130, nothing written
  run.scene = options.scene;
  run.gltfScene = options.gltfScene;
  run.output = outputPath(options);
  run.stats = options.stats;
  run.quiet = options.quiet;

  ProgressBar progress("rendering", !options.quiet && cluster.root());
  if (progress.enabled()) {
    run.settings.progress = [&progress](double f) { progress.update(f); };
    run.settings.noiseProgress = [&progress,
                                  threshold = options.noiseThreshold](const NoiseProgress& noise) {
      progress.setDetail(noiseSummary(noise, threshold));
    };
  }
  run.rendered = [&progress] { progress.finish(); };
  runRenderCommand(run, variant, cluster);
  return 0;
}

// CLI11 would wrap "-1" around to 2^64 - 1 and let 2^64 through.
std::string checkSeed(const std::string& text) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  return !text.empty() && error == std::errc() && stop == end
             ? std::string()
             : "the seed must be a whole number from 0 to 2^64 - 1, got '" + text + "'";
}

void addOutputOptions(CLI::App& command, RenderOptions& options) {
  command.add_option("-o,--output", options.output,
                     "Output image; the format follows the extension (default: SCENE's name "
                     "with .png, in the current folder)");
  command.add_option(
      "--aov", options.aov,
      "AOVs, comma-separated: " + listNames(aovNames()) +
          ", or all (default: none): extra channels of an EXR output, or one false-colour "
          "picture each beside an 8-bit output (NAME.depth.png ...)");
  command.add_option("--stats", options.stats,
                     "Write render statistics as JSON to this file (- for stdout)");
  command.add_flag("--quiet", options.quiet, "Print results only: no progress bar, no summary");
}

void addDisplayOptions(CLI::App& command, RenderOptions& options) {
  command
      .add_option("--exposure", options.exposure,
                  "Exposure in stops: R, G, B scaled by 2^EV before the tone map")
      ->capture_default_str()
      ->check(numberProblem, "");
  command.add_option("--tonemap", options.toneMap,
                     "Tone map: " + toneMapNames() +
                         " (default: pbr-neutral for 8-bit outputs, none "
                         "for float outputs)");
}

void addNoiseOptions(CLI::App& command, RenderOptions& options) {
  command
      .add_option("--noise-threshold", options.noiseThreshold,
                  "Adaptive sampling: a pixel stops once its error estimate and its "
                  "neighbours' are below T (Cycles' Noise Threshold, e.g. 0.01); --spp is the "
                  "cap (default: 0, off: every pixel takes --spp samples)")
      ->check(numberProblem, "");
  command
      .add_option("--min-spp", options.minSpp,
                  "Adaptive sampling: samples before the first test, at least 4 (default: 0, "
                  "Cycles' rule from T: 0.1 -> 32, 0.01 -> 64, 0.001 -> 128)")
      ->check(wholeNumberProblem<int>, "");
  auto* limit = command
                    .add_option("--time-limit", options.timeLimit,
                                "Seconds of tracing after which no new round of 16 samples "
                                "starts (default: none); the image is then not reproducible")
                    ->check(numberProblem, "");
  limit->each([&options](const std::string&) { options.timeLimitGiven = true; });
}

}  // namespace

void addRenderCommand(CLI::App& app, CommandAction& run) {
  auto* command = app.add_subcommand("render", "Render a scene to an image");
  auto options = std::make_shared<RenderOptions>();
  addSceneArgument(*command, options->scene);
  addOutputOptions(*command, *options);
  addSppOption(*command, options->spp);
  addGltfSceneOption(*command, options->gltfScene);
  addThreadsOption(*command, options->threads);
  addResolutionOption(*command, options->resolution);
  command
      ->add_option("--shading", options->shading,
                   "Shading variant: " + ShadingRegistry::builtIn().names())
      ->capture_default_str();
  command->add_option("--cull", options->cull,
                      "Primary rays skip back faces, tested in this space: " + cullSpaceNames() +
                          " (default: no culling)");
  addDisplayOptions(*command, *options);
  command->add_option("--seed", options->seed, "Seed of the sample jitter (same seed, same image)")
      ->capture_default_str()
      ->check(checkSeed, "UINT64");
  addNoiseOptions(*command, *options);
  addIntegratorOptions(*command, options->integrator, options->maxBounces);
  command->add_flag("--one-sided", options->oneSided,
                    "Shade the back of a surface with its outward normal (shows wrongly "
                    "oriented normals dark) instead of as a surface facing the viewer");
  command->callback([&run, options] {
    run = [options](Cluster& cluster) { return runRender(*options, cluster); };
  });
}

}  // namespace covariant
