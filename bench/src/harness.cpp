#include <covariant/bench/harness.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace covariant {

bool isNoisy(const Spread& spread) {
  return spread.max - spread.min > kNoisySpread * std::abs(spread.median);
}

nlohmann::ordered_json toJson(const Spread& spread, bool magnitude) {
  nlohmann::ordered_json j = {{"median", spread.median},
                              {"min", spread.min},
                              {"max", spread.max},
                              {"repetitions", spread.repetitions}};
  if (magnitude) j["noisy"] = isNoisy(spread);
  return j;
}

std::vector<std::string> noisyFigures(const nlohmann::ordered_json& report) {
  const std::string key = "/noisy";
  std::vector<std::string> noisy;
  const nlohmann::ordered_json flat = report.flatten();
  for (const auto& [pointer, value] : flat.items())
    if (pointer.size() > key.size() &&
        pointer.compare(pointer.size() - key.size(), key.size(), key) == 0 && value == true)
      noisy.push_back(pointer.substr(0, pointer.size() - key.size()));
  return noisy;
}

Spread measureRepeated(int warmups, int repetitions, const std::function<double()>& once) {
  for (int i = 0; i < warmups; ++i) once();
  std::vector<double> samples;
  for (int i = 0; i < repetitions; ++i) samples.push_back(once());
  return summarize(samples);
}

namespace {

// Collects every repetition's time per iteration; statistics are ours, over the repetitions.
class CollectingReporter final : public benchmark::BenchmarkReporter {
 public:
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs)
      if (run.run_type == Run::RT_Iteration && !run.error_occurred)
        nanoseconds[run.run_name.function_name].push_back(run.GetAdjustedRealTime());
  }
  std::map<std::string, std::vector<double>> nanoseconds;
};

}  // namespace

std::vector<Spread> runMicroBenchmarks(const std::vector<MicroCase>& cases, bool quick) {
  // No benchmark::Initialize: its command-line flags are not ours, the defaults are what we want.
  benchmark::ClearRegisteredBenchmarks();
  for (const MicroCase& c : cases) {
    benchmark::RegisterBenchmark(c.name.c_str(), [&c](benchmark::State& state) { c.body(state); })
        ->Unit(benchmark::kNanosecond)
        ->MinWarmUpTime(quick ? 0.01 : 0.1)
        ->MinTime(quick ? 0.02 : 0.2)
        ->Repetitions(quick ? 3 : 9);
  }
  CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::ClearRegisteredBenchmarks();
  std::vector<Spread> result;
  for (const MicroCase& c : cases) {
    std::vector<double> perItem;
    for (double ns : reporter.nanoseconds[c.name])
      perItem.push_back(ns / double(c.itemsPerIteration));
    result.push_back(summarize(perItem));
  }
  return result;
}

}  // namespace covariant
