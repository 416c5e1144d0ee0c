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

// The default tolerance, derived per scene (defaultTolerance): a variant agrees with `world`
// when no channel of any pixel differs by more than
//   max(1, B) * (kDefaultRelativeTolerance + eps (8 (s + 1) + 4 min(cond, 1e3)))
// with B the brightest channel of the world image, eps float's 2^-23, s the highest phong
// shininess of the scene's materials (0 without phong) and cond the worst condition number of
// its instances. A first-order bound on float rounding (docs/design.md, "Float error of the shading
// spaces"):
//  - the floor 1e-4: ~50 float operations per shade sit well below it, and it is below one
//    8-bit sRGB step anywhere (>= 1/(255 * 12.92) = 3.0e-4 linear);
//  - 8 eps (s + 1): a cosine rounded by a few eps is raised to the power s, which multiplies
//    its relative error by s (and the diffuse term adds one);
//  - 4 eps min(cond, 1e3): a normal mapped in float turns by eps kappa, kappa <= cond the
//    conditioning of the map at that normal; kappa near cond only on a rim band covering ~1/kappa^2
//    of a smooth surface's image, so that among a render's samples kappa stays below ~1e3;
//  - max(1, B): float's spacing grows with the value.
// On the 60-scene family of tests/renderer/validation_family_test.cpp (cond 10 to 1e7, shininess
// 10 to 500) the worst agreeing variant stays below 0.41 of it, and model-euclidean at least 544
// times over it. Under --integrator path it is multiplied by the vertices a path may have (max
// bounces + 1): a pixel L = sum_k T_k E_k (throughput T_k, the light E_k shaded at vertex k) whose
// every shade and bounce weight rounds by at most r relative is off by at most
// sum_k (k + 1) r T_k E_k <= (max bounces + 1) r L, since vertex k's contribution carries the
// rounding of its own shade and of the k bounce weights before it.
inline constexpr double kDefaultRelativeTolerance = 1e-4;  // the floor of the default
inline constexpr double kToleranceShininessFactor = 8.0;
inline constexpr double kToleranceConditionFactor = 4.0;
inline constexpr double kToleranceConditionCap = 1e3;

// The default tolerance of a scene whose world image's brightest channel is `brightest`, whose
// highest phong shininess is `shininess` and worst condition number `condition`, for paths of at
// most `vertices` vertices (1: direct light); `basis` gets the one-line why
// ("max(1, B 1.59) x (1e-4 + eps (8 (s 500 + 1) + 4 min(cond 1e7, 1e3)))", prefixed with
// "4 vertices x " for paths).
double defaultTolerance(double brightest, double shininess, double condition, int vertices,
                        std::string& basis);

// --integrator path: a decision of a path's sample (BounceSample::margin) closer to its boundary
// than 1e-4 + 4 eps min(cond, 1e3) may go the other way in another space, and a fork there is
// a tie: the world variant draws in float, whose frame and cosines are off by a few eps times the
// conditioning of the normal's map (the default tolerance's term, without the brightness).
double pathTieMargin(double condition);

// The side of VariantComparison::worstRegion, in pixels: large enough to show an instance's
// edge and its neighbourhood, small enough to see single pixels when zoomed.
inline constexpr int kWorstRegionSide = 32;

// validate's default: one sample at each pixel centre (RenderSettings' default antialiases).
inline constexpr int kValidationSamplesPerPixel = 1;

struct ValidationSettings {
  // resolution, spp, threads, seed, progress (AOVs are ignored)
  RenderSettings render = [] {
    RenderSettings settings;
    settings.spp = kValidationSamplesPerPixel;
    return settings;
  }();
  double tolerance = 0.0;  // absolute, on linear RGB; 0: the default above (defaultTolerance)
  std::string reference = "world";
};

// An instance on which a variant's pixels differ from the reference by more than the tolerance.
// A pixel counts for every instance that some of its samples hit in the reference's trace (its
// hit records): on an edge between two instances it counts for both.
struct InstanceDifference {
  std::uint32_t instance = 0;  // index into Scene::instances
  std::string pointer;         // Scene::pointerOf: its JSON pointer or glTF node; empty in code
  std::string name;            // Scene::nameOf: its names, "car > wheel"; empty without
  double conditionNumber = 1.0;
  std::uint64_t pixels = 0;  // its pixels over the tolerance
  double maxAbsError = 0.0;  // the largest difference among them; infinite for NaN or infinity
};

// A rectangle of image pixels, [x, x + width) x [y, y + height); empty: width 0.
struct PixelRegion {
  int x = 0, y = 0, width = 0, height = 0;
  bool empty() const { return width <= 0 || height <= 0; }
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
  // --integrator path: per bounce 0..max bounces, the camera samples whose path first left the
  // reference's there, and the ties among them (hit_records.h, BounceForks); and the pixels over
  // the tolerance left out because every path of theirs that forked forked at a tie (in `ties`
  // too, not in geometricTies).
  std::vector<BounceForks> forks;
  std::uint64_t pathTies = 0;
  // --integrator path: the pixels over the tolerance left out because the variant differs from
  // the reference by no more than the reference differs from itself with every bounce direction
  // turned by the tie margin (VariantRenders::perturbed; in `ties` too).
  std::uint64_t sensitivityTies = 0;
  // Pixels (outside ties) where some channel's difference is NaN or infinite (one image has a
  // NaN or an infinity the other does not): counted in pixelsOverTolerance too.
  std::uint64_t nonFinitePixels = 0;
  // Where the pixels over the tolerance are: the instances they show, most pixels first (ties
  // broken by index), and those where every sample missed (the background).
  std::vector<InstanceDifference> instancesOverTolerance;
  std::uint64_t backgroundPixelsOverTolerance = 0;
  // The square window (kWorstRegionSide pixels, less in a smaller image) holding the most
  // pixels over the tolerance; empty when none is.
  PixelRegion worstRegion;
  VariantStatus status = VariantStatus::kPass;
  std::string reason;  // one sentence: why the status, in the scene's terms
};

struct ValidationReport {
  std::string scene;
  std::string reference;
  Integrator integrator = Integrator::kDirect;
  int maxBounces = 0;             // --integrator path's
  double sensitivityAngle = 0.0;  // --integrator path: VariantRenders::perturbation
  double tieMargin = 0.0;  // --integrator path: a fork's margin below it is a tie (pathTieMargin)
  double tolerance = 0.0;
  std::string toleranceBasis;  // why that tolerance, one line: the bound and its inputs
  bool pass = true;            // the verdict: no variant has status kFail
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
// the pixels flagged in `ties` (geometricTies of hit_records.h; empty: none). A pixel is over the
// tolerance when some channel differs by more, or by NaN or infinity; with `overTolerance`, it is
// 1 there per pixel (0 elsewhere). Fills every field but the name, the status and the instances.
VariantComparison compareImages(const Image& reference, const Image& variant, double tolerance,
                                const std::vector<std::uint8_t>& ties = {},
                                std::vector<std::uint8_t>* overTolerance = nullptr);

// The instances the pixels flagged in `overTolerance` show in `records` (the reference's trace),
// with the largest difference of `reference` and `variant` among each one's pixels: fills
// c.instancesOverTolerance (every such instance, most pixels first) and
// c.backgroundPixelsOverTolerance.
void locateDifferences(VariantComparison& c, const Scene& scene, const HitRecords& records,
                       const Image& reference, const Image& variant,
                       const std::vector<std::uint8_t>& overTolerance);

// Every variant's image and the sample records, before any comparison: the first half of
// validateShading. Under mpirun every rank renders its tiles, and only the rank that gathers the
// complete images compares them.
struct VariantRenders {
  const ShadingVariantInfo* reference = nullptr;
  std::vector<const ShadingVariantInfo*> variants;  // registry order, the reference included
  std::vector<Image> images;                        // same order
  TraceHitRecords records;                          // empty unless two traces were made
  // --integrator path: the reference rendered kSensitivityRenders more times in the same trace,
  // each bounce direction turned by `perturbation` radians (perturbed_variant.h); else empty.
  std::vector<Image> perturbed;
  double perturbation = 0.0;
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

// Instances of a variant's instancesOverTolerance the JSON lists (it gives the total too), and
// the table.
inline constexpr std::size_t kJsonInstancesListed = 100;
inline constexpr std::size_t kTableInstancesListed = 5;
// --integrator path: the perturbed renders of the reference that measure its sensitivity.
inline constexpr int kSensitivityRenders = 2;

// The `validate --json` report (README). psnr_db is null where the images are identical (infinite
// PSNR).
std::string validationJson(const ValidationReport& report);

// The table `covariant validate` prints, and under it, for each failing variant, where it fails:
// the instances with the most pixels over the tolerance, and the pixels with a NaN or infinite
// difference.
std::string validationTable(const ValidationReport& report);

// "identical" for identical images (infinite PSNR), else the PSNR in dB with one decimal.
std::string psnrText(double psnrDb);

}  // namespace covariant
