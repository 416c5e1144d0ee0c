#include <covariant/renderer/culling.h>
#include <covariant/renderer/memory_budget.h>
#include <covariant/scenes/scene_file.h>
#include <covariant/scenes/scene_loader.h>
#include <covariant/util/format_bytes.h>
#include <covariant/util/output_file.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include <covariant/util/report_output.h>
#include "commands.h"
#include "common_options.h"

namespace covariant {

namespace {

struct CullOptions {
  std::string scene;
  int gltfScene = -1;
  std::string json;
  bool quiet = false;
};

void printCullTable(std::FILE* out, const std::string& scene, const CullReport& report) {
  std::fprintf(out, "scene          %s\n", scene.c_str());
  std::fprintf(out, "triangles      %s in %s\n", formatCount(report.triangles, "triangle").c_str(),
               formatCount(report.instances, "instance").c_str());
  if (report.skippedInstances)
    std::fprintf(out,
                 "skipped        %zu analytic-sphere instances (no triangles, not classified)\n",
                 report.skippedInstances);
  std::fprintf(out, "%-14s %12s %12s %18s\n", "space", "back-facing", "ns/triangle",
               "setup ns/instance");
  for (const CullSpaceResult& space : report.spaces)
    std::fprintf(out, "%-14s %12zu %12.3f %18.2f\n", std::string(toString(space.space)).c_str(),
                 space.backFacing, space.nsPerTriangle, space.setupNsPerInstance);
  std::fprintf(out, "disagreements  %zu\n", report.disagreements);
  std::fprintf(out, "ties           %zu (eye on the plane: |pi.e| <= %g of its terms)\n",
               report.ties, kTieEpsilon);
}

int runCull(const CullOptions& options) {
  const Scene scene =
      loadAnyScene(options.scene, loadLimitsForAvailableMemory(), {options.gltfScene, &std::cerr});
  checkReportTarget(options.json);
  const CullReport report = classifyBackFaces(scene, cullCameraOf(scene.camera));
  if (!options.quiet) printCullTable(textStream(options.json), options.scene, report);
  writeReport(options.json, cullReportJson(report));
  // Like validate: a disagreement between spaces is a failed check (exit 1).
  return report.disagreements ? 1 : 0;
}

}  // namespace

void addCullCommand(CLI::App& app, CommandAction& run) {
  auto* command = app.add_subcommand(
      "cull",
      "Classify every triangle as back- or front-facing from the camera eye in four spaces");
  auto options = std::make_shared<CullOptions>();
  addSceneArgument(*command, options->scene);
  addGltfSceneOption(*command, options->gltfScene);
  command->add_option("--json", options->json,
                      "Write the classification and timings as JSON to this file (- for stdout)");
  command->add_flag("--quiet", options->quiet,
                    "Print nothing: the exit code says whether the spaces agree (and --json "
                    "still writes)");
  command->callback([&run, options] { run = [options](Cluster&) { return runCull(*options); }; });
}

}  // namespace covariant
