#include <covariant/bench/run.h>

#include <covariant/bench/harness.h>
#include <covariant/bench/sections.h>
#include <covariant/renderer/memory_budget.h>
#include <covariant/renderer/render_cancelled.h>
#include <covariant/renderer/render_limits.h>
#include <covariant/report/run_stats.h>
#include <covariant/scenes/instance_grid.h>
#include <covariant/scenes/scene_file.h>
#include <covariant/scenes/scene_loader.h>
#include <covariant/util/available_memory.h>
#include <covariant/util/format_bytes.h>
#include <covariant/util/input_error.h>
#include <covariant/util/nearest_name.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <thread>

namespace covariant {

namespace {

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
      {"sampler",
       [](const Scene&, const BenchOptions& o, Report& r) { r["sampler"] = benchSampler(o); }},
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
      {"cycles",
       [](const Scene&, const BenchOptions& o, Report& r) { r["cycles"] = benchCycles(o); }},
  };
  return sections;
}

void checkSections(const std::vector<std::string>& sections) {
  const std::vector<std::string> known = benchSectionNames();
  for (const std::string& name : sections)
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw InputError("--sections", "unknown section '" + name + "' " + nameHint(name, known));
}

// Counts within what a scene may hold, whose largest grid (the default ones too) with its records
// and Embree scene fits in memory now.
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

// The scaling counts once checked; none when the section does not run.
std::vector<std::size_t> checkedCounts(const BenchRunOptions& options) {
  checkThreadCount(options.threads);
  checkSections(options.sections);
  return runsBenchSection(options, "scaling")
             ? checkScalingCounts(options.scalingCounts, options.quick)
             : std::vector<std::size_t>{};
}

Report runSections(const Scene& scene, const BenchRunOptions& run, const BenchOptions& options) {
  Report report;
  report["quick"] = options.quick;
  report["hardware_threads"] = std::thread::hardware_concurrency();
  for (const Section& section : benchSections()) {
    if (!runsBenchSection(run, section.name)) continue;
    if (run.cancel && run.cancel->load()) throw RenderCancelled();
    section.run(scene, options, report);
  }
  // An interrupt during the last section (which also stops the renderers it runs as children,
  // in the same process group) is an interrupted run, not a report.
  if (run.cancel && run.cancel->load()) throw RenderCancelled();
  report["peak_rss_bytes"] = peakRssBytes();
  return report;
}

}  // namespace

std::vector<std::string> benchSectionNames() {
  std::vector<std::string> names;
  for (const Section& section : benchSections()) names.push_back(section.name);
  return names;
}

bool runsBenchSection(const BenchRunOptions& options, const std::string& section) {
  const std::vector<std::string>& chosen = options.sections;
  return chosen.empty() || std::find(chosen.begin(), chosen.end(), section) != chosen.end();
}

void checkBenchOptions(const BenchRunOptions& options) {
  checkedCounts(options);
}

Report runBench(const BenchRunOptions& run, std::FILE* out) {
  BenchOptions options;
  options.scalingCounts = checkedCounts(run);
  const auto start = std::chrono::steady_clock::now();
  // The traversal scene: the one given, or the 10,000-instance anisotropic grid.
  const Scene scene =
      run.scene.empty() ? makeInstanceGrid(10000, GridTransform::kAnisotropic, 1, 24, 1024, 1024)
                        : loadAnyScene(run.scene, loadLimitsForAvailableMemory(), {-1, &std::cerr});
  if (run.beforeRun) run.beforeRun();

  options.quick = run.quick;
  options.threads = run.threads;
  options.print = run.print;
  options.out = out;
  if (run.print)
    std::fprintf(out, "covariant bench%s: %u hardware threads\n", run.quick ? " --quick" : "",
                 std::thread::hardware_concurrency());
  Report report = runSections(scene, run, options);
  report["noisy_figures"] = noisyFigures(report);
  report["seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (run.print)
    std::fprintf(out, "\nbench took %.1f s, peak resident set %s\n",
                 report["seconds"].get<double>(),
                 formatBytes(report["peak_rss_bytes"].get<std::uint64_t>()).c_str());
  return report;
}

}  // namespace covariant
