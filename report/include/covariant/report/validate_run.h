#pragma once

#include <covariant/renderer/shading_registry.h>
#include <covariant/renderer/validation.h>

#include <covariant/cluster/cluster.h>

#include <atomic>
#include <cstdio>
#include <functional>
#include <string>

namespace covariant {

struct ValidateOptions {
  std::string scene;
  int gltfScene = -1;      // a glTF file's scene; -1: its default
  std::string json;        // empty: no JSON report
  std::string outDir;      // empty: no images
  std::string report;      // empty: no HTML report
  double tolerance = 0.0;  // 0: derived per scene (defaultTolerance, validation.h)
  int spp = kValidationSamplesPerPixel;
  // Direct light, as render's --integrator direct, or every variant's own paths (docs/design.md,
  // "Every bounce in every space"), with --max-bounces.
  std::string integrator = "direct";
  int maxBounces = kDefaultMaxBounces;
  int threads = 0;
  int width = 0, height = 0;  // 0: the camera's resolution
  bool quiet = false;         // results only: the table, no summary line
  std::string commandLine;    // as typed, for the HTML report; empty: called as a library
  std::function<void(double fractionDone)> progress;
  // Polled while rendering; once true, RenderCancelled is thrown and nothing is written.
  const std::atomic<bool>* cancel = nullptr;
};

// `covariant validate` in `cluster` (a cluster of one outside mpirun): checks every output target
// first, renders the scene with every variant of `registry` and compares each to `world`
// (validation.h), prints the table to `out`, writes the JSON report and the HTML page
// (validation_page.h) and, with an output folder, each variant's image as <name>.png and a heat map
// of its difference to world as <name>-diff.png. Returns 0 when every variant expected equal agrees
// and 1 when one differs (the outputs are written either way); user errors are InputError.
int runValidateCommand(const ValidateOptions& options, const ShadingRegistry& registry,
                       Cluster& cluster, std::FILE* out);

}  // namespace covariant
