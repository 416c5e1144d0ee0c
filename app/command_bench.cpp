#include <covariant/renderer/memory_budget.h>
#include <covariant/report/run_stats.h>
#include <covariant/scenes/instance_grid.h>
#include <covariant/scenes/scene_file.h>
#include <covariant/scenes/scene_loader.h>
#include <covariant/util/format_bytes.h>
#include <covariant/util/input_error.h>
#include <covariant/util/nearest_name.h>
#include <covariant/util/output_file.h>
#include "render_limits.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

#include <covariant/bench/harness.h>
#include <covariant/bench/plot.h>
#include <covariant/bench/sections.h>
#include <covariant/util/report_output.h>
#include "commands.h"
#include "common_options.h"

namespace covariant {

namespace {

struct BenchCommandOptions {
  std::string scene;
  std::string json;
  std::string plot;
  bool quick = false;
  int threads = 0;
  std::vector<std::string> sections;     // empty: all
  std::vector<long long> scalingCounts;  // empty: the section's defaults
};

using Report = nlohmann::ordered_json;

// The sections in the order they run; "shading" writes shading_ggx too, "scaling" writes
// scaling_ratios.
struct Section {
  const char* name;
  void (*run)(const Scene& scene, const BenchOptions& options, Report& report);
};

const std::vector<Section>& benchSections() {
  static const std::vector<Section> sections = {
      {"normal_matrix", [](const Scene&, const BenchOptions& o,
                           Report& r) { r["normal_matrix"] = benchNormalMatrix(o); }},
      {"hit_transform", [](const Scene&, const BenchOptions& o,
                           Report& r) { r["hit_transform"] = benchHitTransform(o); }},
      {"shading",
       [](const Scene&, const BenchOptions& o, Report& r) {
         r["shading"] = benchShading(o);
         r["shading_ggx"] = benchShadingGgx(o);
       }},
      {"culling",
       [](const Scene&, const BenchOptions& o, Report& r) { r["culling"] = benchCulling(o); }},
      {"traversal", [](const Scene& s, const BenchOptions& o,
                       Report& r) { r["traversal"] = benchTraversal(s, o); }},
      {"threads",
       [](const Scene& s, const BenchOptions& o, Report& r) { r["threads"] = benchThreads(s, o); }},
      {"scaling",
       [](const Scene&, const BenchOptions& o, Report& r) {
         r["scaling"] = benchScaling(o);
         r["scaling_ratios"] = benchScalingRatios(r["scaling"], o);
       }},
      {"embree_viewer", [](const Scene&, const BenchOptions& o,
                           Report& r) { r["embree_viewer"] = benchEmbreeViewer(o); }},
  };
  return sections;
}

std::vector<std::string> sectionNames() {
  std::vector<std::string> names;
  for (const Section& section : benchSections()) names.push_back(section.name);
  return names;
}

void checkSections(const std::vector<std::string>& sections) {
  const std::vector<std::string> known = sectionNames();
  for (const std::string& name : sections)
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw InputError("--sections", "unknown section '" + name + "' " + nameHint(name, known));
}

bool selected(const std::vector<std::string>& sections, const std::string& name) {
  return sections.empty() || std::find(sections.begin(), sections.end(), name) != sections.end();
}

// Counts within what a scene may hold, whose largest grid (the default ones too) with its records
// and Embree scene fits in memory now: exit 2 or 3 before minutes of other sections.
std::vector<std::size_t> checkScalingCounts(const std::vector<long long>& counts, bool quick) {
  const std::size_t most = LoadLimits{}.maxInstances;
  std::vector<std::size_t> result;
  for (long long count : counts) {
    if (count < 1 || static_cast<unsigned long long>(count) > most)
      throw InputError("--scaling-counts",
                       "instance counts must be between 1 and " + std::to_string(most));
    result.push_back(static_cast<std::size_t>(count));
  }
  std::sort(result.begin(), result.end());  // the table reads by count, each once
  result.erase(std::unique(result.begin(), result.end()), result.end());
  BenchOptions effective;
  effective.quick = quick;
  effective.scalingCounts = result;
  const std::size_t largest = scalingCounts(effective).back();
  requireMemory(largest * sizeof(Instance) + estimateInstanceTraceBytes(largest),
                std::string(counts.empty() ? "bench" : "--scaling-counts") +
                    ": the scaling row of " + std::to_string(largest) + " instances");
  return result;
}

// "warning: ..." on stderr when figures spread so wide that the machine was busy.
void warnIfNoisy(const nlohmann::ordered_json& report) {
  const std::vector<std::string> noisy = noisyFigures(report);
  if (noisy.empty()) return;
  std::fprintf(stderr,
               "warning: %zu figures spread over %.0f%% of their median, so the machine was busy "
               "and the medians are not to be trusted: %s\n",
               noisy.size(), 100 * kNoisySpread, listNames(noisy, 4).c_str());
}

Report runSections(const Scene& scene, const std::vector<std::string>& sections,
                   const BenchOptions& options) {
  Report report;
  report["quick"] = options.quick;
  report["hardware_threads"] = std::thread::hardware_concurrency();
  for (const Section& section : benchSections())
    if (selected(sections, section.name)) section.run(scene, options, report);
  report["peak_rss_bytes"] = peakRssBytes();
  return report;
}

int runBench(const BenchCommandOptions& o) {
  checkThreadCount(o.threads);
  checkSections(o.sections);
  const bool scaling = selected(o.sections, "scaling");
  if (!o.plot.empty() && !scaling)
    throw InputError("--plot", "it draws the scaling section, which --sections leaves out");
  const std::vector<std::size_t> counts =
      scaling ? checkScalingCounts(o.scalingCounts, o.quick) : std::vector<std::size_t>{};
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
  options.scalingCounts = counts;
  options.out = textStream(o.json);
  std::fprintf(options.out, "covariant bench%s: %u hardware threads\n", o.quick ? " --quick" : "",
               std::thread::hardware_concurrency());
  Report report = runSections(scene, o.sections, options);
  report["noisy_figures"] = noisyFigures(report);
  report["seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(options.out, "\nbench took %.1f s, peak resident set %s\n",
               report["seconds"].get<double>(),
               formatBytes(report["peak_rss_bytes"].get<std::uint64_t>()).c_str());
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
  command
      ->add_option("--sections", options->sections,
                   "Run only these sections, comma-separated: " + listNames(sectionNames()))
      ->delimiter(',');
  command
      ->add_option("--scaling-counts", options->scalingCounts,
                   "The scaling section's instance counts, comma-separated (default: 1,100,10000,"
                   "1000000,10000000; 1,100,10000 with --quick)")
      ->delimiter(',')
      ->check(wholeNumberProblem<std::size_t>, "");
  addThreadsOption(*command, options->threads);
  command->callback([&run, options] { run = [options](Cluster&) { return runBench(*options); }; });
}

}  // namespace covariant
