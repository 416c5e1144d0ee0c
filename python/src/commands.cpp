#include "commands.h"

#include <covariant/bench/run.h>
#include <covariant/renderer/aov.h>
#include <covariant/renderer/cull_filter.h>
#include <covariant/renderer/culling.h>
#include <covariant/renderer/memory_budget.h>
#include <covariant/renderer/render_settings.h>
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/scene_info.h>
#include <covariant/renderer/setting_error.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/renderer/validation.h>
#include <covariant/report/info_report.h>
#include <covariant/report/validation_page.h>
#include <covariant/scenes/scene_file.h>
#include <covariant/util/input_error.h>
#include <covariant/util/nearest_name.h>
#include <covariant/util/output_file.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>

#include "json_value.h"
#include "released_call.h"
#include "scene_object.h"

namespace py = pybind11;

namespace covariant::python {

namespace {

// InputError at the keyword argument a RenderSettings member comes from.
void checkSettings(const RenderSettings& settings) {
  try {
    checkRenderSettings(settings);
  } catch (const SettingError& e) {
    const std::string& member = e.setting();
    const std::string message = std::string(e.what()).substr(e.location().size() + 2);
    for (const auto& [setting, argument] : {std::pair{"width", "resolution"},
                                            {"height", "resolution"},
                                            {"noiseThreshold", "noise_threshold"},
                                            {"minSamples", "min_spp"},
                                            {"timeLimit", "time_limit"},
                                            {"maxBounces", "max_bounces"}})
      if (member == setting) throw InputError(argument, message);
    throw InputError(member, message);
  }
}

// `value` as T, or an InputError at `argument` saying what was expected.
template <class T>
T castArgument(const py::object& value, const char* argument, const char* expected) {
  try {
    return py::cast<T>(value);
  } catch (const py::cast_error&) {
    throw InputError(argument,
                     std::string("expected ") + expected + ", got " + std::string(py::repr(value)));
  }
}

// None: no limit; 0 would read as none, so it is refused like a negative time.
void setTimeLimit(const py::object& timeLimit, RenderSettings& settings) {
  if (timeLimit.is_none()) return;
  settings.timeLimit = castArgument<double>(timeLimit, "time_limit", "a number of seconds");
  if (!(settings.timeLimit > 0.0))
    throw InputError("time_limit", "the time limit must be a number of seconds above 0, got " +
                                       std::string(py::repr(timeLimit)));
}

void setResolution(const py::object& resolution, RenderSettings& settings) {
  if (resolution.is_none()) return;
  const auto size = castArgument<std::vector<int>>(resolution, "resolution", "(width, height)");
  if (size.size() != 2) throw InputError("resolution", "expected (width, height)");
  settings.width = size[0];
  settings.height = size[1];
}

// "geometric_normal" (a Python name) or "geometric-normal" (the command's), alike.
std::string libraryAovName(std::string name) {
  for (char& c : name)
    if (c == '_') c = '-';
  return name;
}
std::string pythonAovName(std::string name) {
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
}

unsigned aovsOf(const py::object& aovs) {
  std::vector<std::string> names =
      py::isinstance<py::str>(aovs)
          ? std::vector<std::string>{aovs.cast<std::string>()}
          : castArgument<std::vector<std::string>>(aovs, "aovs", "a list of AOV names or a string");
  std::string list;
  for (const std::string& name : names) list += libraryAovName(name) + ",";
  try {
    return parseAovList(list);
  } catch (const InputError& e) {
    throw InputError("aovs", e.what());
  }
}

Integrator integratorOf(const std::string& name) {
  const std::optional<Integrator> integrator = parseIntegrator(name);
  if (!integrator)
    throw InputError("integrator",
                     "unknown integrator '" + name + "' " + nameHint(name, integratorNames()));
  return *integrator;
}

const ShadingVariantInfo& variantOf(const ShadingRegistry& registry, const std::string& name) {
  std::vector<std::string> known;
  for (const ShadingVariantInfo& info : registry.all()) known.push_back(info.name);
  const ShadingVariantInfo* variant = registry.find(name);
  if (!variant)
    throw InputError("shading", "unknown variant '" + name + "' " + nameHint(name, known));
  return *variant;
}

PrimaryFilterFactory cullFilterOf(const py::object& cull) {
  if (cull.is_none()) return {};
  const std::string name = cull.cast<std::string>();
  const auto space = parseCullSpace(name);
  if (!space) {
    std::vector<std::string> known;
    for (CullSpace s : kAllCullSpaces) known.emplace_back(toString(s));
    throw InputError("cull", "unknown space '" + name + "' " + nameHint(name, known));
  }
  return backFaceCullingFilter(*space);
}

// Channels [first, first + count) of `image` as a float32 (H, W, count) array.
py::array_t<float> channels(const Image& image, int first, int count) {
  py::array_t<float> out({image.height, image.width, count});
  float* to = out.mutable_data();
  const std::size_t pixels = std::size_t(image.width) * image.height, stride = image.channelCount();
  for (std::size_t p = 0; p < pixels; ++p)
    for (int c = 0; c < count; ++c) to[p * count + c] = image.pixels[p * stride + first + c];
  return out;
}

// "color" (R, G, B), "alpha" (A) and each AOV by its Python name.
py::dict outputsOf(const Image& image, unsigned aovs) {
  py::dict out;
  out["color"] = channels(image, 0, 3);
  out["alpha"] = channels(image, 3, 1);
  for (const std::string& name : aovNames(aovs)) {
    const std::vector<std::string> names = aovChannelNames(parseAovList(name));
    out[py::str(pythonAovName(name))] =
        channels(image, image.channelIndex(names.front()), static_cast<int>(names.size()));
  }
  return out;
}

py::dict render(SceneObject& scene, int spp, const py::object& resolution,
                const std::string& shading, const py::object& aovs, int threads, std::uint64_t seed,
                bool oneSided, const py::object& cull, double noiseThreshold, int minSpp,
                const py::object& timeLimit, const std::string& integrator, int maxBounces,
                const py::object& progress) {
  const ShadingRegistry registry = ShadingRegistry::builtIn();
  const ShadingVariantInfo& variant = variantOf(registry, shading);
  RenderSettings settings;
  settings.integrator = integratorOf(integrator);
  settings.maxBounces = maxBounces;
  settings.spp = spp;
  settings.threads = threads;
  settings.seed = seed;
  settings.twoSided = !oneSided;
  settings.aovs = aovsOf(aovs);
  settings.primaryFilter = cullFilterOf(cull);
  settings.noiseThreshold = noiseThreshold;
  settings.minSamples = minSpp;
  setTimeLimit(timeLimit, settings);
  setResolution(resolution, settings);
  checkSettings(settings);
  SceneObject::Hold hold(scene);
  Image image;
  runReleased(
      [&](const WorkControl& control) {
        RenderSettings run = settings;
        run.cancel = control.cancel;
        run.progress = control.progress;
        Renderer renderer(scene.scene(), run);
        image = renderer.render(variant);
      },
      progress);
  return outputsOf(image, settings.aovs);
}

// The scene's file for reports, or what built it.
std::string sceneName(const Scene& scene) {
  return scene.path.empty() ? std::string("<arrays>") : scene.path;
}

py::dict validate(SceneObject& scene, const py::object& resolution, int spp, int threads,
                  std::uint64_t seed, const py::object& tolerance, const py::object& page,
                  const py::object& progress, const std::string& integrator, int maxBounces) {
  ValidationSettings settings;
  settings.render.spp = spp;
  settings.render.threads = threads;
  settings.render.seed = seed;
  settings.render.integrator = integratorOf(integrator);
  settings.render.maxBounces = maxBounces;
  setResolution(resolution, settings.render);
  checkSettings(settings.render);
  if (!tolerance.is_none()) settings.tolerance = tolerance.cast<double>();
  if (!(settings.tolerance >= 0.0) || !std::isfinite(settings.tolerance))
    throw InputError("tolerance", "tolerance must be a finite number >= 0 (None: the default)");
  const std::optional<std::string> pagePath =
      page.is_none() ? std::nullopt : std::optional<std::string>(py::str(page));
  if (pagePath) checkWritableTarget(*pagePath);  // before the work, like the command
  const ShadingRegistry registry = ShadingRegistry::builtIn();
  SceneObject::Hold hold(scene);
  ValidationReport report;
  std::string html;
  runReleased(
      [&](const WorkControl& control) {
        ValidationSettings run = settings;
        run.render.cancel = control.cancel;
        run.render.progress = control.progress;
        report = validateShading(scene.scene(), registry, run);
        report.scene = sceneName(scene.scene());
        if (!pagePath) return;
        // The page quotes ns/triangle as an aside: 3 samples of 1 ms, as the command does.
        const CullReport culling = classifyBackFaces(
            scene.scene(), cullCameraOf(scene.scene().camera), CullTiming{3, 0.001});
        html = validationPageHtml({&report, &scene.scene(), &registry, &culling, utcNow(), {}});
      },
      progress);
  if (pagePath) writeFileAtomically(*pagePath, html);
  return fromJson(validationJson(report));
}

py::dict info(SceneObject& scene, bool instances) {
  SceneObject::Hold hold(scene);
  std::string json;
  runReleased(
      [&](const WorkControl&) {
        json = infoJson(sceneName(scene.scene()), scene.scene(), describeScene(scene.scene()),
                        instances);
      },
      py::none());
  return fromJson(json);
}

py::dict cull(SceneObject& scene) {
  SceneObject::Hold hold(scene);
  std::string json;
  runReleased(
      [&](const WorkControl&) {
        json = cullReportJson(classifyBackFaces(scene.scene(), cullCameraOf(scene.scene().camera)));
      },
      py::none());
  return fromJson(json);
}

// The command's option names in bench's errors, as the keyword arguments they come from.
void checkBench(const BenchRunOptions& options) {
  try {
    checkBenchOptions(options);
  } catch (const InputError& e) {
    std::string argument = e.location().substr(2);  // "--scaling-counts" -> "scaling_counts"
    for (char& c : argument)
      if (c == '-') c = '_';
    throw InputError(argument, std::string(e.what()).substr(e.location().size() + 2));
  }
}

py::dict bench(bool quick, const py::object& sections, int threads,
               const py::object& scalingCounts) {
  BenchRunOptions options;
  options.quick = quick;
  options.threads = threads;
  options.print = false;
  if (!sections.is_none())
    options.sections = py::isinstance<py::str>(sections)
                           ? std::vector<std::string>{sections.cast<std::string>()}
                           : castArgument<std::vector<std::string>>(
                                 sections, "sections", "a list of section names or a string");
  if (!scalingCounts.is_none())
    options.scalingCounts = castArgument<std::vector<long long>>(scalingCounts, "scaling_counts",
                                                                 "a list of instance counts");
  checkBench(options);
  std::string json;
  runReleased(
      [&](const WorkControl& control) {
        BenchRunOptions run = options;
        run.cancel = control.cancel;
        json = runBench(run, stdout).dump();
      },
      py::none());
  return fromJson(json);
}

SceneObject load(const std::string& path, int gltfScene) {
  std::optional<Scene> scene;
  runReleased(
      [&](const WorkControl&) {
        scene = loadAnyScene(path, loadLimitsForAvailableMemory(), {gltfScene, nullptr});
      },
      py::none());
  return SceneObject(std::move(*scene));
}

}  // namespace

void bindCommands(py::module_& m) {
  m.def(
      "load",
      [](const std::string& path, const py::object& gltfScene) {
        return load(path, gltfScene.is_none() ? -1 : gltfScene.cast<int>());
      },
      py::arg("path"), py::arg("gltf_scene") = py::none(),
      "Loads a scene file (.json, docs/scene-format.md) or a glTF 2.0 file (.gltf, .glb) into a\n"
      "Scene. gltf_scene picks a glTF file's scene (None: its default). Errors raise InputError\n"
      "with the place (FILE:LINE:COL: /json/pointer) or ResourceError (too large for memory).");
  m.def("render", &render, py::arg("scene"), py::kw_only(), py::arg("spp") = 16,
        py::arg("resolution") = py::none(), py::arg("shading") = "world",
        py::arg("aovs") = py::tuple(), py::arg("threads") = 0, py::arg("seed") = 0,
        py::arg("one_sided") = false, py::arg("cull") = py::none(),
        py::arg("noise_threshold") = 0.0, py::arg("min_spp") = 0,
        py::arg("time_limit") = py::none(), py::arg("integrator") = "path",
        py::arg("max_bounces") = kDefaultMaxBounces, py::arg("progress") = py::none(),
        "Renders the scene and returns a dict of float32 (H, W, C) arrays, row 0 at the top:\n"
        "'color' (H, W, 3) linear RGB, 'alpha' (H, W, 1), and each AOV asked for by name:\n"
        "'normal', 'geometric_normal', 'position', 'albedo', 'variance' (H, W, 3), 'depth',\n"
        "'instance' (H, W, 1; the instance index, -1 where nothing was hit), 'samples'\n"
        "(H, W, 1). spp: samples per pixel, the cap under a noise threshold (AOVs but\n"
        "variance and samples are point-sampled at pixel centres); noise_threshold: adaptive\n"
        "sampling, a pixel stops once its error estimate and its neighbours' are below it\n"
        "(Cycles' Noise Threshold; 0: off); min_spp: samples before the first test (0:\n"
        "Cycles' rule from the threshold); time_limit: seconds of tracing after which no new\n"
        "round of samples starts (None: none; the image is then not reproducible);\n"
        "integrator: 'path' (path tracing, global illumination) or 'direct' (direct light\n"
        "only); max_bounces: bounces of a path after the camera's hit (0: direct light alone;\n"
        "12, Cycles' default); resolution: (width, height), None for the camera's; shading: a "
        "shading variant by\n"
        "name; threads: 0 for every core; one_sided: shade back faces with their outward\n"
        "normal; cull: a space by name, as `render --cull` takes, in which primary rays skip\n"
        "back faces. The GIL is released while rendering; Ctrl-C raises KeyboardInterrupt\n"
        "within a tile. progress(fraction) is called on this thread; returning False stops\n"
        "the render and raises Cancelled.");
  m.def("validate", &validate, py::arg("scene"), py::kw_only(), py::arg("resolution") = py::none(),
        py::arg("spp") = 1, py::arg("threads") = 0, py::arg("seed") = 0,
        py::arg("tolerance") = py::none(), py::arg("report") = py::none(),
        py::arg("progress") = py::none(), py::arg("integrator") = "direct",
        py::arg("max_bounces") = kDefaultMaxBounces,
        "Renders the scene with every shading variant over the same rays, compares each to\n"
        "'world' and returns the report as a dict, the same as `covariant validate --json`\n"
        "(its 'pass' is the verdict). tolerance: the largest difference per channel that\n"
        "counts as equal (None: 1e-4 of the brightest value). report: a path to write the\n"
        "self-contained HTML page to, checked before rendering. integrator: 'direct', or\n"
        "'path': every variant traces its own paths, up to max_bounces, and each variant's\n"
        "'forks' count where they leave world's. Interrupts and progress as in render().");
  m.def("info", &info, py::arg("scene"), py::kw_only(), py::arg("instances") = false,
        "The scene's description as a dict, the same as `covariant info --json`: counts,\n"
        "transform classes, bounds, camera; with instances=True one entry per instance too.");
  m.def("cull", &cull, py::arg("scene"),
        "Classifies every triangle of every instance as back- or front-facing from the camera\n"
        "eye in the four spaces and returns the dict of `covariant cull --json` (its\n"
        "'disagreements' is the check).");
  m.def("bench", &bench, py::arg("quick") = true, py::arg("sections") = py::none(),
        py::arg("threads") = 0, py::arg("scaling_counts") = py::none(),
        "Runs the benchmark sections and returns the report as a dict, the same as\n"
        "`covariant bench --json`; nothing is printed. quick: small sizes and few repetitions\n"
        "(the command's default is the full run); sections: names to run (None: all, as\n"
        "`bench --sections` lists them); threads: 0 for every core; scaling_counts: the\n"
        "scaling section's instance counts (None: its defaults). The traversal section times\n"
        "the 10,000-instance anisotropic grid. The GIL is released; Ctrl-C raises\n"
        "KeyboardInterrupt once the running section ends.");
}

}  // namespace covariant::python
