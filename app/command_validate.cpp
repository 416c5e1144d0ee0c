#include <covariant/renderer/shading_registry.h>
#include <covariant/report/validate_run.h>

#include <cstdio>
#include <memory>
#include <utility>

#include <covariant/cluster/cluster.h>
#include <covariant/renderer/render_limits.h>
#include <covariant/renderer/render_settings.h>
#include <covariant/renderer/setting_error.h>
#include <covariant/util/report_output.h>
#include "commands.h"
#include "common_options.h"
#include "interrupt.h"
#include "progress_bar.h"
#include "resolution_option.h"

namespace covariant {

namespace {

struct ValidateCliOptions {
  ValidateOptions validate;
  std::string resolution;
};

// --max-bounces by the renderer's rule, under the option's name.
void checkMaxBounces(int maxBounces) {
  RenderSettings settings;
  settings.maxBounces = maxBounces;
  try {
    checkRenderSettings(settings);
  } catch (const SettingError& e) {
    throw InputError("--max-bounces", std::string(e.what()).substr(e.location().size() + 2));
  }
}

int runValidate(ValidateCliOptions& options, Cluster& cluster) {
  checkSamplesPerPixel(options.validate.spp);  // under the option names, before any work
  checkThreadCount(options.validate.threads);
  checkMaxBounces(options.validate.maxBounces);
  if (!options.resolution.empty())
    parseResolution(options.resolution, options.validate.width, options.validate.height);
  ProgressBar progress("validating", !options.validate.quiet);
  // Cleared when rendering completes, before the table goes to stdout.
  if (progress.enabled())
    options.validate.progress = [&progress](double f) {
      progress.update(f);
      if (f >= 1.0) progress.finish();
    };
  installInterruptHandler(cluster.distributed());
  options.validate.cancel = &interruptRequested();  // Ctrl-C: exit 130, nothing written
  const ShadingRegistry registry = ShadingRegistry::builtIn();
  return runValidateCommand(options.validate, registry, cluster, textStream(options.validate.json));
}

}  // namespace

void addValidateCommand(CLI::App& app, CommandAction& run, std::string commandLine) {
  auto* command = app.add_subcommand(
      "validate", "Render with every shading variant over the same rays and compare each to world");
  auto options = std::make_shared<ValidateCliOptions>();
  ValidateOptions& v = options->validate;
  v.commandLine = std::move(commandLine);
  addSceneArgument(*command, v.scene);
  addGltfSceneOption(*command, v.gltfScene);
  command->add_option("--json", v.json,
                      "Write the comparison report as JSON to this file (- for stdout)");
  command->add_option("--report", v.report,
                      "Write a self-contained HTML page (images included) of the comparison to "
                      "this file");
  command->add_option("--out-dir", v.outDir,
                      "Write each variant's image (NAME.png) and a heat map of its difference to "
                      "world (NAME-diff.png) into this folder");
  command
      ->add_option("--tolerance", v.tolerance,
                   "Largest absolute difference per channel that counts as equal (0: derived "
                   "from the scene's brightest value, shininess and condition number; the table "
                   "prints how)")
      ->capture_default_str()
      ->check(numberProblem, "");
  addSppOption(*command, v.spp);
  addIntegratorOptions(*command, v.integrator, v.maxBounces);
  addThreadsOption(*command, v.threads);
  addResolutionOption(*command, options->resolution);
  command->add_flag("--quiet", v.quiet, "Print results only: the table, no progress bar");
  command->callback([&run, options] {
    run = [options](Cluster& cluster) { return runValidate(*options, cluster); };
  });
}

}  // namespace covariant
