#include <covariant/renderer/memory_budget.h>
#include <covariant/renderer/scene_info.h>
#include <covariant/scenes/scene_file.h>
#include <covariant/scenes/scene_loader.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include <covariant/report/info_report.h>
#include <covariant/util/report_output.h>
#include "commands.h"
#include "common_options.h"

namespace covariant {

namespace {

struct InfoOptions {
  std::string scene;
  int gltfScene = -1;
  bool instances = false;
  std::string json;
};

int runInfo(const InfoOptions& options) {
  const Scene scene =
      loadAnyScene(options.scene, loadLimitsForAvailableMemory(), {options.gltfScene, &std::cerr});
  checkReportTarget(options.json);
  const SceneInfo info = describeScene(scene);
  std::FILE* out = textStream(options.json);
  printSceneSummary(out, options.scene, scene, info);
  if (options.instances) printInstanceTable(out, scene);
  if (!options.json.empty())
    writeReport(options.json, infoJson(options.scene, scene, info, options.instances));
  return 0;
}

}  // namespace

void addInfoCommand(CLI::App& app, CommandAction& run) {
  auto* command = app.add_subcommand(
      "info", "Print prototypes, instances, triangles, transform classes, bounds and camera");
  auto options = std::make_shared<InfoOptions>();
  addSceneArgument(*command, options->scene);
  addGltfSceneOption(*command, options->gltfScene);
  command->add_flag("--instances", options->instances,
                    "Also list every instance: mesh, transform class, mirror, determinant, "
                    "condition number, pointer and name");
  command->add_option("--json", options->json,
                      "Write the same as JSON to this file (- for stdout)");
  command->callback([&run, options] { run = [options](Cluster&) { return runInfo(*options); }; });
}

}  // namespace covariant
