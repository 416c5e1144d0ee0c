#pragma once

// Measurement machinery of `covariant bench`: Google Benchmark runs the micro-benchmarks
// (nanoseconds per item); seconds-long figures go through measureRepeated. Both warm up first,
// repeat, and report the median with its spread.

#include <covariant/renderer/spread.h>

#include <benchmark/benchmark.h>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace covariant {

// A figure whose repetitions range over more than this fraction of its median was measured on
// a busy machine: the median is not to be trusted.
constexpr double kNoisySpread = 0.10;
bool isNoisy(const Spread& spread);

// {"median", "min", "max", "repetitions"}, and "noisy" for a magnitude (a time, a rate); a
// difference such as an overhead may be near 0, where a relative spread means nothing.
nlohmann::ordered_json toJson(const Spread& spread, bool magnitude = true);

// The JSON pointers of the spreads marked noisy in a bench report, in report order.
std::vector<std::string> noisyFigures(const nlohmann::ordered_json& report);

// Runs `once` `warmups` times unmeasured, then `repetitions` times; each call returns its figure.
Spread measureRepeated(int warmups, int repetitions, const std::function<double()>& once);

struct MicroCase {
  std::string name;
  std::int64_t itemsPerIteration = 1;
  std::function<void(benchmark::State&)> body;  // the timed loop: for (auto _ : state) {...}
};

// Nanoseconds per item for each case, in the order given.
std::vector<Spread> runMicroBenchmarks(const std::vector<MicroCase>& cases, bool quick);

}  // namespace covariant
