#include <covariant/renderer/memory_budget.h>
#include <covariant/renderer/output_file.h>
#include <covariant/scenes/instance_grid.h>
#include <covariant/scenes/nearest_name.h>
#include <covariant/scenes/scene_file.h>
#include <covariant/scenes/scene_loader.h>
#include "render_limits.h"
#include "run_stats.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

#include "bench_harness.h"
#include "bench_plot.h"
#include "bench_sections.h"
#include "commands.h"
#include "common_options.h"
#include "report_output.h"

namespace covariant {

namespace {

struct BenchCommandOptions {
  std::string scene;
  std::string json;
  std::string plot;
  bool quick = false;
  int threads = 0;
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

nlohmann::ordered_json runSections(const Scene& scene, const BenchOptions& options) {
  nlohmann::ordered_json report;
  report["quick"] = options.quick;
  report["hardware_threads"] = std::thread::hardware_concurrency();
  report["normal_matrix"] = benchNormalMatrix(options);
  report["hit_transform"] = benchHitTransform(options);
  report["shading"] = benchShading(options);
  report["culling"] = benchCulling(options);
  report["traversal"] = benchTraversal(scene, options);
  report["threads"] = benchThreads(scene, options);
  report["scaling"] = benchScaling(options);
  report["scaling_ratios"] = benchScalingRatios(report["scaling"], options);
  report["embree_viewer"] = benchEmbreeViewer(options);
  report["peak_rss_bytes"] = peakRssBytes();
  return report;
}

int runBench(const BenchCommandOptions& o) {
  checkThreadCount(o.threads);
  const auto start = std::chrono::steady_clock::now();
  // The traversal scene: the one given, or the 10,000-instance anisotropic grid.
  const Scene scene = o.scene.empty()
                          ? makeInstanceGrid(10000, GridTransform::kAnisotropic, 1, 24, 1024, 1024)
                          : loadAnyScene(o.scene, loadLimitsForAvailableMemory(), {-1, &std::cerr});
  checkReportTarget(o.json);
  if (!o.plot.empty()) checkWritableTarget(o.plot);

  BenchOptions options;
  options.quick = o.quick;
  options.threads = o.threads;
  options.out = textStream(o.json);
  std::fprintf(options.out, "covariant bench%s: %u hardware threads\n", o.quick ? " --quick" : "",
               std::thread::hardware_concurrency());
  nlohmann::ordered_json report = runSections(scene, options);
  report["noisy_figures"] = noisyFigures(report);
  report["seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(options.out, "\nbench took %.1f s\n", report["seconds"].get<double>());
  warnIfNoisy(report);
  writeReport(o.json, report.dump(2) + "\n");
  if (!o.plot.empty() && plotScaling(report["scaling"], o.plot))
    std::fprintf(options.out, "scaling plot: %s\n", o.plot.c_str());
  return 0;
}

}  // namespace

void addBenchCommand(CLI::App& app, CommandAction& run) {
  auto* command = app.add_subcommand(
      "bench", "Benchmark normal matrices, hit mapping, shading, traversal and scaling");
  auto options = std::make_shared<BenchCommandOptions>();
  command->add_option("SCENE", options->scene,
                      "Scene for the traversal section, JSON or glTF (default: 10,000 "
                      "anisotropic instances)");
  command->add_option("--json", options->json,
                      "Write the report as JSON to this file (- for stdout)");
  command->add_option("--plot", options->plot,
                      "Draw the scaling curves with gnuplot into this PNG (default: no plot)");
  command->add_flag("--quick", options->quick,
                    "Small sizes and few repetitions (well under a minute)");
  addThreadsOption(*command, options->threads);
  command->callback([&run, options] { run = [options] { return runBench(*options); }; });
}

}  // namespace covariant
