#pragma once

// `covariant bench` as a library call: which sections run, with what, and the report they make.

#include <atomic>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace covariant {

struct BenchRunOptions {
  std::string scene;  // the traversal section's scene; empty: 10,000 anisotropic instances
  bool quick = false;
  int threads = 0;                       // 0: every core
  std::vector<std::string> sections;     // empty: all
  std::vector<long long> scalingCounts;  // empty: the scaling section's defaults
  bool print = true;                     // the heading, each section's table and the last line
  // Called once the options are checked and the scene loaded, before any section runs (the
  // command checks its output files here).
  std::function<void()> beforeRun;
  // Polled between sections; once true, RenderCancelled is thrown.
  const std::atomic<bool>* cancel = nullptr;
};

// The section names in the order they run (README).
std::vector<std::string> benchSectionNames();

// True when `options` runs the section.
bool runsBenchSection(const BenchRunOptions& options, const std::string& section);

// InputError at "--threads", "--sections" or "--scaling-counts" unless the options are valid, and
// ResourceError unless the scaling section's largest grid fits in memory now: exit before minutes
// of other sections. runBench checks them too.
void checkBenchOptions(const BenchRunOptions& options);

// Runs the sections chosen, printing to `out`, and returns the report of `bench --json`.
nlohmann::ordered_json runBench(const BenchRunOptions& options, std::FILE* out);

}  // namespace covariant
