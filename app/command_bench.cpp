#include <covariant/bench/harness.h>
#include <covariant/bench/plot.h>
#include <covariant/bench/run.h>
#include <covariant/util/input_error.h>
#include <covariant/util/nearest_name.h>
#include <covariant/util/output_file.h>
#include <covariant/util/report_output.h>

#include <cstdio>
#include <memory>

#include "commands.h"
#include "common_options.h"

namespace covariant {

namespace {

struct BenchCommandOptions {
  BenchRunOptions run;
  std::string json;
  std::string plot;
};

// "warning: ..." on stderr when figures spread so wide that the machine was busy.
void warnIfNoisy(const nlohmann::ordered_json& report) {
  const std::vector<std::string> noisy = noisyFigures(report);
  if (noisy.empty()) return;
  std::fprintf(stderr,
               "warning: %zu figures spread over %.0f%% of their median, so the machine was busy "
               "and the medians are not to be trusted: %s\n",
               noisy.size(), 100 * kNoisySpread, listNames(noisy, 4).c_str());
}

int runBenchCommand(const BenchCommandOptions& o) {
  checkBenchOptions(o.run);
  if (!o.plot.empty() && !runsBenchSection(o.run, "scaling"))
    throw InputError("--plot", "it draws the scaling section, which --sections leaves out");
  BenchRunOptions run = o.run;
  run.beforeRun = [&o] {
    checkReportTarget(o.json);
    if (!o.plot.empty()) checkWritableTarget(o.plot);
  };
  std::FILE* out = textStream(o.json);
  const nlohmann::ordered_json report = runBench(run, out);
  warnIfNoisy(report);
  writeReport(o.json, report.dump(2) + "\n");
  if (!o.plot.empty() && plotScaling(report["scaling"], o.plot))
    std::fprintf(out, "scaling plot: %s\n", o.plot.c_str());
  return 0;
}

}  // namespace

void addBenchCommand(CLI::App& app, CommandAction& run) {
  auto* command = app.add_subcommand(
      "bench", "Benchmark normal matrices, hit mapping, shading, traversal and scaling");
  auto options = std::make_shared<BenchCommandOptions>();
  command->add_option("SCENE", options->run.scene,
                      "Scene for the traversal section, JSON or glTF (default: 10,000 "
                      "anisotropic instances)");
  command->add_option("--json", options->json,
                      "Write the report as JSON to this file (- for stdout)");
  command->add_option("--plot", options->plot,
                      "Draw the scaling curves with gnuplot into this PNG (default: no plot)");
  command->add_flag("--quick", options->run.quick,
                    "Small sizes and few repetitions (well under a minute)");
  command
      ->add_option("--sections", options->run.sections,
                   "Run only these sections, comma-separated: " + listNames(benchSectionNames()))
      ->delimiter(',');
  command
      ->add_option("--scaling-counts", options->run.scalingCounts,
                   "The scaling section's instance counts, comma-separated (default: 1,100,10000,"
                   "1000000,10000000; 1,100,10000 with --quick)")
      ->delimiter(',')
      ->check(wholeNumberProblem<std::size_t>, "");
  addThreadsOption(*command, options->run.threads);
  command->callback(
      [&run, options] { run = [options](Cluster&) { return runBenchCommand(*options); }; });
}

}  // namespace covariant
