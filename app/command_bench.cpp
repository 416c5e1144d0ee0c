#include <covariant/renderer/memory_budget.h>
#include <covariant/renderer/output_file.h>
#include <covariant/scenes/instance_grid.h>
#include <covariant/scenes/scene_file.h>
#include <covariant/scenes/scene_loader.h>
#include "render_limits.h"
#include "run_stats.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "bench_plot.h"
#include "bench_sections.h"
#include "commands.h"

namespace covariant {

namespace {

struct BenchCommandOptions {
  std::string scene;
  std::string json;
  std::string plot;
  bool quick = false;
  int threads = 0;
};

int runBench(const BenchCommandOptions& o) {
  checkThreadCount(o.threads);
  const auto start = std::chrono::steady_clock::now();
  // The traversal scene: the one given, or the 10,000-instance anisotropic grid.
  const Scene scene = o.scene.empty()
                          ? makeInstanceGrid(10000, GridTransform::kAnisotropic, 1, 24, 1024, 1024)
                          : loadAnyScene(o.scene, loadLimitsForAvailableMemory(), {-1, &std::cerr});
  std::string plot = o.plot;
  if (plot.empty())
    plot = o.json.empty()
               ? "bench-scaling.png"
               : (std::filesystem::path(o.json).replace_extension("").string() + "-scaling.png");
  if (!o.json.empty()) checkWritableTarget(o.json, true);
  checkWritableTarget(plot);

  BenchOptions options;
  options.quick = o.quick;
  options.threads = o.threads;
  std::printf("covariant bench%s: %u hardware threads\n", o.quick ? " --quick" : "",
              std::thread::hardware_concurrency());
  nlohmann::ordered_json report;
  report["quick"] = o.quick;
  report["hardware_threads"] = std::thread::hardware_concurrency();
  report["normal_matrix"] = benchNormalMatrix(options);
  report["hit_transform"] = benchHitTransform(options);
  report["shading"] = benchShading(options);
  report["culling"] = benchCulling(options);
  report["traversal"] = benchTraversal(scene, options);
  report["threads"] = benchThreads(scene, options);
  report["scaling"] = benchScaling(options);
  report["peak_rss_bytes"] = peakRssBytes();
  report["seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("\nbench took %.1f s\n", report["seconds"].get<double>());
  if (!o.json.empty()) writeFileAtomically(o.json, report.dump(2) + "\n");
  if (plotScaling(report["scaling"], plot)) std::printf("scaling plot: %s\n", plot.c_str());
  return 0;
}

}  // namespace

void addBenchCommand(CLI::App& app, CommandAction& run) {
  auto* command = app.add_subcommand(
      "bench", "Benchmark normal matrices, hit mapping, shading, traversal and scaling");
  auto options = std::make_shared<BenchCommandOptions>();
  command->add_option("SCENE", options->scene,
                      "Scene for the traversal section (default: 10,000 instances)");
  command->add_option("--json", options->json, "Write the report as JSON to this file");
  command->add_option("--plot", options->plot,
                      "Scaling plot PNG (default: beside --json, or bench-scaling.png)");
  command->add_flag("--quick", options->quick, "Small sizes and few repetitions (under 30 s)");
  command->add_option("--threads", options->threads, "Worker threads (0 = all cores)");
  command->callback([&run, options] { run = [options] { return runBench(*options); }; });
}

}  // namespace covariant
