#pragma once

// The sections of `covariant bench` (README: normal_matrix, hit_transform, sampler, shading with
// shading_ggx, culling,
// traversal, threads, scaling,
// scaling_ratios, embree_viewer, cycles), each returning its JSON and printing its table.

#include <covariant/scenes/scene.h>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <vector>

namespace covariant {

struct BenchOptions {
  bool quick = false;
  bool print = true;  // tables on `out`
  std::FILE* out = stdout;
  int threads = 0;
  std::vector<std::size_t> scalingCounts;  // the scaling section's counts; empty: its defaults
};

nlohmann::ordered_json benchNormalMatrix(const BenchOptions& options);
nlohmann::ordered_json benchHitTransform(const BenchOptions& options);
// ns per Owen-scrambled Sobol 2D sample (sobolSample2D) over the draws of path-traced pixels.
nlohmann::ordered_json benchSampler(const BenchOptions& options);
nlohmann::ordered_json benchShading(const BenchOptions& options);
// The same points shaded with the glTF metallic-roughness BRDF (GGX) instead of Blinn-Phong.
nlohmann::ordered_json benchShadingGgx(const BenchOptions& options);
nlohmann::ordered_json benchCulling(const BenchOptions& options);
nlohmann::ordered_json benchTraversal(const Scene& scene, const BenchOptions& options);
nlohmann::ordered_json benchThreads(const Scene& scene, const BenchOptions& options);
// The scaling section's instance counts: options.scalingCounts, or 1 to 10^7 (10^4 with --quick).
std::vector<std::size_t> scalingCounts(const BenchOptions& options);
nlohmann::ordered_json benchScaling(const BenchOptions& options);
// Embree's `viewer --benchmark` against the renderer's primary rays on the 10,000-instance
// anisotropic grid, alternated; {"skipped": why} when the viewer is not installed.
nlohmann::ordered_json benchEmbreeViewer(const BenchOptions& options);
// Blender's Cycles (CPU, direct light) against the renderer on the same glTF file of the
// anisotropic grid, alternated; {"skipped": why} when blender is not on the PATH.
nlohmann::ordered_json benchCycles(const BenchOptions& options);
// Per transform class, Mrays/s of the scaling rows at 10^6 instances over 10^4 (10^4 over 10^2
// with --quick): what the count costs at the grid's fixed view. Empty when the rows do not hold
// both counts.
nlohmann::ordered_json benchScalingRatios(const nlohmann::ordered_json& rows,
                                          const BenchOptions& options);

}  // namespace covariant
