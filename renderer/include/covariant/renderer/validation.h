#pragma once

// `covariant validate` as a library: render a scene with every shading variant of a registry over
// the same rays and samples, and compare each image to the `world` reference with OpenImageIO.

#include <covariant/renderer/hit_records.h>
#include <covariant/renderer/image.h>
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/scene_info.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/scenes/scene.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace covariant {

// The default tolerance, relative to the image range: a variant agrees with `world` when no
// channel of any pixel differs by more than kDefaultRelativeTolerance * max(1, brightest channel
// value of the world image). Why 1e-4:
//  - float noise sits well below it. Shading is ~50 float operations, each off by up to 2^-24
//    (6e-8) relative; a phong exponent s multiplies a cosine's relative error by s (40 in the
//    scenes), and the modeling-space metric by up to cond(A)^2 (G = A^T A). On every scene in
//    scenes/, at 80x60 to 1024x768 and 1 to 9 spp, the worst difference of a variant that
//    agrees is 1e-5 of the range for the variants sharing world's trace and 2.1e-5 for
//    `flattened` outside its geometric ties: a margin of 5 or more.
//  - it sits below anything visible: one code value of an 8-bit sRGB output is at least
//    1/(255 * 12.92) = 3.0e-4 in linear light (the steepest, darkest part of the curve), so a
//    variant that passes cannot change a single pixel of a PNG by more than one step.
//  - the range factor keeps it relative to what float can resolve: float's spacing grows with
//    the value, so scenes brighter than 1 get a proportionally larger absolute tolerance.
inline constexpr double kDefaultRelativeTolerance = 1e-4;

// validate's default: one sample at each pixel centre (RenderSettings' default antialiases).
inline constexpr int kValidationSamplesPerPixel = 1;

struct ValidationSettings {
  // resolution, spp, threads, seed, progress (AOVs are ignored)
  RenderSettings render = [] {
    RenderSettings settings;
    settings.spp = kValidationSamplesPerPixel;
    return settings;
  }();
  double tolerance = 0.0;  // absolute, on linear RGB; 0: the default above
  std::string reference = "world";
};

// What a variant's comparison concludes: kPass and kFail for a variant expected equal to the
// reference, kMeasured for one that may differ here (it is measured, never failed).
enum class VariantStatus { kPass, kFail, kMeasured };
const char* toString(VariantStatus status);  // "pass", "fail", "measured"

struct VariantComparison {
  std::string name;
  bool expectedEqual = true;  // false: "may-differ", measured but never failed
  double maxAbsError = 0.0;
  double rmse = 0.0;
  double psnrDb = std::numeric_limits<double>::infinity();  // identical images: +infinity
  std::uint64_t pixelsOverTolerance = 0;
  // Pixels left out of the comparison because the variant traced other geometry (the baked
  // scene) and some sample of the pixel saw another instance, or another set of lights, than the
  // reference's sample did (hit_records.h): a tie between two surfaces, or a shadow edge,
  // decided by float rounding in the two traces, not a shading error.
  std::uint64_t geometricTies = 0;
  std::vector<std::uint8_t> ties;  // per pixel, 1 for a tie; empty when it shares the trace
  VariantStatus status = VariantStatus::kPass;
  std::string reason;  // one sentence: why the status, in the scene's terms
};

struct ValidationReport {
  std::string scene;
  std::string reference;
  double tolerance = 0.0;
  bool pass = true;  // the verdict: no variant has status kFail
  int width = 0, height = 0, spp = 0;
  std::uint64_t seed = 0;
  int threads = 0;          // worker threads used (the setting resolved: never 0)
  std::string sceneSha256;  // hex digest of the scene file; set by the caller that read it
  SceneInfo transforms;     // rigid, similarity, anisotropic, mirror counts
  std::vector<VariantComparison> variants;  // every variant but the reference, registry order
  std::vector<std::string> imageNames;      // every variant, the reference included
  std::vector<Image> images;                // R, G, B; same order as imageNames
  RenderStats stats;
};

// Compares the RGB channels of `variant` to `reference` with ImageBufAlgo::compare, leaving out
// the pixels flagged in `ties` (geometricTies of hit_records.h; empty: none).
VariantComparison compareImages(const Image& reference, const Image& variant, double tolerance,
                                const std::vector<std::uint8_t>& ties = {});

// Every variant's image and the sample records, before any comparison: the first half of
// validateShading. Under mpirun every rank renders its tiles, and only the rank that gathers the
// complete images compares them.
struct VariantRenders {
  const ShadingVariantInfo* reference = nullptr;
  std::vector<const ShadingVariantInfo*> variants;  // registry order, the reference included
  std::vector<Image> images;                        // same order
  TraceHitRecords records;                          // empty unless two traces were made
  RenderStats stats;
  int threads = 0;  // worker threads used (the setting resolved: never 0)
};

// Renders every variant of `registry` in one Renderer::render call (one trace shared by all
// variants over the instanced scene, one over the same samples for those that trace the baked
// scene, both recording every sample's hit). Throws InputError naming the ValidationSettings
// member for an unknown reference or a bad tolerance.
VariantRenders renderVariants(const Scene& scene, const ShadingRegistry& registry,
                              const ValidationSettings& settings);

// Compares each variant's image to the reference's. Variants with Agreement::kSimilarityOnly are
// expected equal only when every instance is a similarity.
ValidationReport compareVariants(const Scene& scene, const ValidationSettings& settings,
                                 VariantRenders renders);

// renderVariants, then compareVariants.
ValidationReport validateShading(const Scene& scene, const ShadingRegistry& registry,
                                 const ValidationSettings& settings);

// The `validate --json` report (README). psnr_db is null where the images are identical (infinite
// PSNR).
std::string validationJson(const ValidationReport& report);

// The table `covariant validate` prints.
std::string validationTable(const ValidationReport& report);

}  // namespace covariant
