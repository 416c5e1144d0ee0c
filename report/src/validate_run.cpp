#include <covariant/report/validate_run.h>

#include <covariant/cluster/cluster.h>
#include <covariant/cluster/tile_exchange.h>
#include <covariant/renderer/culling.h>
#include <covariant/renderer/difference_heat_map.h>
#include <covariant/renderer/image_output.h>
#include <covariant/renderer/memory_budget.h>
#include <covariant/renderer/validation.h>
#include <covariant/report/run_stats.h>
#include <covariant/report/validation_page.h>
#include <covariant/scenes/scene_file.h>
#include <covariant/scenes/scene_loader.h>
#include <covariant/util/format_bytes.h>
#include <covariant/util/input_error.h>
#include <covariant/util/output_file.h>
#include <covariant/util/report_output.h>
#include "file_sha256.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>

namespace covariant {

namespace fs = std::filesystem;

namespace {

std::string imagePath(const std::string& folder, const std::string& name) {
  return (fs::path(folder) / (name + ".png")).string();
}
std::string heatMapPath(const std::string& folder, const std::string& name) {
  return (fs::path(folder) / (name + "-diff.png")).string();
}

// True when `file` (--json, --report) lies directly inside an --out-dir that does not exist yet:
// the folder is created before the reports are written, so the file cannot be checked on its own.
bool inNewOutDir(const ValidateOptions& options, const std::string& file) {
  if (file.empty() || options.outDir.empty()) return false;
  std::error_code ec;
  if (fs::exists(options.outDir, ec)) return false;
  const fs::path folder = fs::weakly_canonical(fs::absolute(options.outDir), ec);
  const fs::path parent = fs::weakly_canonical(fs::absolute(file).parent_path(), ec);
  return !ec && folder == parent;
}

// The report is an HTML page: a name that says otherwise (r.txt, r.json) is a mistake to catch
// before the render, not a file that opens in the wrong program.
void checkHtmlExtension(const std::string& report) {
  if (report.empty()) return;
  std::string extension = fs::path(report).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension != ".html" && extension != ".htm")
    throw InputError("--report", "'" + report +
                                     "' does not end in .html or .htm, and the report is an "
                                     "HTML page; name it e.g. " +
                                     fs::path(report).replace_extension(".html").string());
}

// Every file the command will write, checked before any rendering. The output folder may be
// new (it is created after rendering), but then its parent must be a writable folder.
void checkTargets(const ValidateOptions& options, const ShadingRegistry& registry) {
  if (!inNewOutDir(options, options.json)) checkReportTarget(options.json);
  checkHtmlExtension(options.report);
  if (!options.report.empty() && !inNewOutDir(options, options.report))
    checkWritableTarget(options.report, true);
  if (options.outDir.empty()) return;
  std::error_code ec;
  if (!fs::exists(options.outDir, ec)) {
    checkWritableTarget(options.outDir);
    return;
  }
  if (!fs::is_directory(options.outDir, ec))
    throw InputError(options.outDir, "--out-dir exists and is not a folder");
  for (const ShadingVariantInfo& info : registry.all()) {
    checkOutputPath(imagePath(options.outDir, info.name));
    checkWritableTarget(heatMapPath(options.outDir, info.name));
  }
}

ValidationSettings settingsOf(const ValidateOptions& options) {
  ValidationSettings settings;
  settings.tolerance = options.tolerance;
  settings.render.spp = options.spp;
  settings.render.threads = options.threads;
  settings.render.width = options.width;
  settings.render.height = options.height;
  settings.render.integrator = *parseIntegrator(options.integrator);  // checked by its option
  settings.render.maxBounces = options.maxBounces;
  settings.render.progress = options.progress;
  settings.render.cancel = options.cancel;
  return settings;
}

void writeHtmlReport(const ValidateOptions& options, const ValidationReport& report,
                     const Scene& scene, const ShadingRegistry& registry) {
  // The page quotes ns/triangle as an aside: 3 samples of 1 ms, not cull's 7 of 5 ms (a twelfth
  // of the time).
  const CullReport culling =
      classifyBackFaces(scene, cullCameraOf(scene.camera), CullTiming{3, 0.001});
  const ValidationPage page{&report, &scene, &registry, &culling, utcNow(), options.commandLine};
  writeFileAtomically(options.report, validationPageHtml(page));
}

void writeImages(const ValidateOptions& options, const ValidationReport& report) {
  std::size_t reference = 0;
  for (std::size_t v = 0; v < report.images.size(); ++v) {
    writeImage(report.images[v], imagePath(options.outDir, report.imageNames[v]));
    if (report.imageNames[v] == report.reference) reference = v;
  }
  for (std::size_t v = 0; v < report.images.size(); ++v)
    if (v != reference)
      writeDifferenceHeatMap(report.images[reference], report.images[v], report.tolerance,
                             heatMapPath(options.outDir, report.imageNames[v]));
}

}  // namespace

int runValidateCommand(const ValidateOptions& options, const ShadingRegistry& registry,
                       Cluster& cluster, std::FILE* out) {
  if (!(options.tolerance >= 0.0) || !std::isfinite(options.tolerance))
    throw InputError("--tolerance", "tolerance must be a finite number >= 0 (0: the default)");
  // Under mpirun every rank loads the scene from rank 0's bytes and renders the tiles it is
  // handed; rank 0 alone holds the complete images, compares them and writes (distributed.md).
  const Scene scene = cluster.loadScene(options.scene, loadLimitsForAvailableMemory(),
                                        {options.gltfScene, &std::cerr});
  cluster.agree([&] { checkTargets(options, registry); }, true);
  // Rank 0 read the file; the others have its bytes only.
  const std::string sceneSha256 = cluster.root() ? fileSha256(options.scene) : std::string();

  ValidationSettings settings = settingsOf(options);
  TileExchange exchange(cluster);
  exchange.prepare(settings.render);
  VariantRenders renders;
  exchange.run([&] { renders = renderVariants(scene, registry, settings); });
  renders.stats = exchange.combine(std::move(renders.stats));
  exchange.combine(renders.records.paths);  // each rank compared the paths of its own tiles
  if (!cluster.root()) return 0;            // its images hold only the tiles it rendered
  ValidationReport report = compareVariants(scene, settings, std::move(renders));
  report.sceneSha256 = sceneSha256;

  if (!options.quiet)
    std::fprintf(out, "%s: %dx%d, %d spp, %s, build %s, render %s%s\n", options.scene.c_str(),
                 report.stats.width, report.stats.height, report.stats.spp,
                 formatCount(report.images.size(), "variant").c_str(),
                 formatSeconds(report.stats.buildSeconds).c_str(),
                 formatSeconds(report.stats.renderSeconds).c_str(),
                 distributedSummary(report.stats).c_str());
  std::fputs(validationTable(report).c_str(), out);
  std::fflush(out);

  if (!options.outDir.empty()) fs::create_directories(options.outDir);
  writeReport(options.json, validationJson(report));
  if (!options.report.empty()) writeHtmlReport(options, report, scene, registry);
  if (!options.outDir.empty()) writeImages(options, report);
  return report.pass ? 0 : 1;
}

}  // namespace covariant
