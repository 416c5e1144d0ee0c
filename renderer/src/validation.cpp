#include <covariant/renderer/validation.h>

#include <covariant/renderer/hit_records.h>
#include <covariant/renderer/versions.h>
#include <covariant/util/format_bytes.h>
#include <covariant/util/input_error.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <tbb/task_arena.h>
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "difference_locations.h"
#include "image_buf.h"
#include "perturbed_variant.h"

namespace covariant {

namespace {

OIIO::ROI rgbOf(const OIIO::ImageBuf& buffer) {
  OIIO::ROI roi = buffer.roi();
  roi.chbegin = 0;
  roi.chend = 3;
  return roi;
}

// The brightest RGB value of an image (the "image range" of the default tolerance).
double peakOf(const Image& image) {
  const OIIO::ImageBuf buffer = wrapImage(image);
  const OIIO::ImageBufAlgo::PixelStats stats =
      OIIO::ImageBufAlgo::computePixelStats(buffer, rgbOf(buffer));
  double peak = 0.0;
  for (int c = 0; c < 3; ++c)
    if (std::isfinite(stats.max[c])) peak = std::max(peak, double(stats.max[c]));
  return peak;
}

// The highest phong shininess of the materials the instances use; 0 without phong.
double highestShininess(const Scene& scene) {
  double highest = 0.0;
  for (const Instance& instance : scene.instances) {
    const Material& material = scene.materials[instance.material];
    if (material.type == MaterialType::kPhong) highest = std::max(highest, material.shininess);
  }
  return highest;
}

std::string formatted(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string formatted(const char* format, ...) {
  char text[512];
  va_list arguments;
  va_start(arguments, format);
  std::vsnprintf(text, sizeof text, format, arguments);
  va_end(arguments);
  return text;
}

// %.3g, with exponents short (1e7, not 1e+07) and small values as powers (1e-4, not 0.0001).
std::string compact(double x) {
  std::string text = formatted(x != 0.0 && std::abs(x) < 1e-3 ? "%.2e" : "%.3g", x);
  const std::size_t e = text.find('e');
  if (e == std::string::npos) return text;
  std::string mantissa = text.substr(0, e), exponent = text.substr(e + 1);
  if (mantissa.find('.') != std::string::npos) {
    mantissa.erase(mantissa.find_last_not_of('0') + 1);
    if (mantissa.back() == '.') mantissa.pop_back();
  }
  const bool negative = exponent[0] == '-';
  exponent.erase(0, exponent.find_first_not_of("+-0"));
  return mantissa + "e" + (negative ? "-" : "") + exponent;
}

// "/instances/2 "shelf board"": an instance as the table and the page name it.
std::string instanceLabel(const InstanceDifference& d) {
  const std::string where = d.pointer.empty() ? "#" + std::to_string(d.instance) : d.pointer;
  return d.name.empty() ? where : where + " \"" + d.name + "\"";
}

// "1 pixel differs", "3 pixels differ".
std::string differ(unsigned long long pixels) {
  return formatCount(pixels, "pixel") + (pixels == 1 ? " differs" : " differ");
}

// The status of a compared variant and the sentence that says why.
void judge(VariantComparison& c, const ShadingVariantInfo& info, const SceneInfo& transforms,
           const std::string& reference) {
  const auto over = static_cast<unsigned long long>(c.pixelsOverTolerance);
  std::string ties = c.geometricTies ? " (" + formatCount(c.geometricTies, "pixel") +
                                           " of geometric ties left out)"
                                     : std::string();
  if (c.pathTies)
    ties += " (" + formatCount(c.pathTies, "pixel") + " of paths forked at ties left out)";
  if (c.sensitivityTies)
    ties += " (" + formatCount(c.sensitivityTies, "pixel") + " within " + reference +
            "'s own path sensitivity left out)";
  if (!c.expectedEqual) {
    c.status = VariantStatus::kMeasured;
    c.reason = formatted(
        "may differ: it is exact only for similarity transforms and %zu instance%s anisotropic; "
        "%s from %s by more than the tolerance%s",
        transforms.anisotropic, transforms.anisotropic == 1 ? " is" : "s are", differ(over).c_str(),
        reference.c_str(), ties.c_str());
    return;
  }
  const std::string why = info.agreement == Agreement::kAlways
                              ? "expected equal for every transform"
                              : "expected equal because every instance is a similarity";
  c.status = c.pixelsOverTolerance == 0 ? VariantStatus::kPass : VariantStatus::kFail;
  c.reason =
      c.status == VariantStatus::kPass
          ? formatted("%s, and no pixel differs from %s by more than the tolerance%s", why.c_str(),
                      reference.c_str(), ties.c_str())
          : formatted(
                "%s, but %s from %s by more than the tolerance "
                "(largest difference %.3g)%s",
                why.c_str(), differ(over).c_str(), reference.c_str(), c.maxAbsError, ties.c_str());
}

}  // namespace

double defaultTolerance(double brightest, double shininess, double condition, int vertices,
                        std::string& basis) {
  constexpr double eps = std::numeric_limits<float>::epsilon();
  const double rounding =
      eps * (kToleranceShininessFactor * (shininess + 1.0) +
             kToleranceConditionFactor * std::min(condition, kToleranceConditionCap));
  basis = "max(1, B " + compact(brightest) + ") x (" + compact(kDefaultRelativeTolerance) +
          " + eps (" + compact(kToleranceShininessFactor) + " (s " + compact(shininess) +
          " + 1) + " + compact(kToleranceConditionFactor) + " min(cond " + compact(condition) +
          ", " + compact(kToleranceConditionCap) + ")))";
  if (vertices > 1) basis = std::to_string(vertices) + " vertices x " + basis;
  return std::max(1, vertices) * std::max(1.0, brightest) * (kDefaultRelativeTolerance + rounding);
}

double pathTieMargin(double condition) {
  constexpr double eps = std::numeric_limits<float>::epsilon();
  return kDefaultRelativeTolerance +
         eps * kToleranceConditionFactor * std::min(condition, kToleranceConditionCap);
}

const char* toString(VariantStatus status) {
  switch (status) {
    case VariantStatus::kPass:
      return "pass";
    case VariantStatus::kFail:
      return "fail";
    case VariantStatus::kMeasured:
      return "measured";
  }
  return "?";
}

VariantComparison compareImages(const Image& reference, const Image& variant, double tolerance,
                                const std::vector<std::uint8_t>& ties,
                                std::vector<std::uint8_t>* overToleranceMask) {
  const std::size_t pixelCount = static_cast<std::size_t>(reference.width) * reference.height;
  if (reference.width != variant.width || reference.height != variant.height ||
      reference.channelCount() < 3 || variant.channelCount() != reference.channelCount() ||
      (!ties.empty() && ties.size() != pixelCount))
    throw std::invalid_argument("compareImages: images of different shapes");
  VariantComparison result;
  const Image* compared = &variant;
  Image masked;
  if (!ties.empty()) {
    // A tie pixel takes the reference's RGB, so it contributes no error; RMSE is rescaled to
    // the pixels actually compared below.
    masked = variant;
    const std::size_t channels = reference.channelCount();
    for (std::size_t p = 0; p < pixelCount; ++p) {
      if (!ties[p]) continue;
      std::copy_n(&reference.pixels[p * channels], 3, &masked.pixels[p * channels]);
      ++result.geometricTies;
    }
    compared = &masked;
  }
  const OIIO::ImageBuf a = wrapImage(reference), b = wrapImage(*compared);
  const float threshold = static_cast<float>(tolerance);
  (void)OIIO::geterror();  // clears a stale message of an earlier, unrelated OIIO call
  const OIIO::ImageBufAlgo::CompareResults stats =
      OIIO::ImageBufAlgo::compare(a, b, threshold, threshold, rgbOf(a));
  // CompareResults::error is also set when some pixel fails; only a message means trouble.
  if (stats.error) {
    const std::string message = OIIO::geterror();
    if (!message.empty()) throw std::runtime_error("image comparison failed: " + message);
  }
  result.maxAbsError = stats.maxerror;
  result.rmse = stats.rms_error;
  result.psnrDb = stats.PSNR;
  const double pixels = double(reference.width) * reference.height;
  if (result.geometricTies > 0) {
    const double kept = pixels - double(result.geometricTies);
    result.rmse = kept > 0 ? stats.rms_error * std::sqrt(pixels / kept) : 0.0;
    // OIIO's definition, for a peak of 1: PSNR = 20 log10(1 / RMSE).
    result.psnrDb = result.rmse > 0 ? 20.0 * std::log10(1.0 / result.rmse)
                                    : std::numeric_limits<double>::infinity();
  }
  // The failing pixels are counted here rather than taken from compare's nfail: they are located
  // from this mask, and a NaN difference exceeds no threshold in compare, so that a variant
  // producing NaN could pass.
  OverTolerance over = overTolerance(reference, variant, threshold, ties);
  result.pixelsOverTolerance = over.pixels;
  result.nonFinitePixels = over.nonFinite;
  if (over.nonFinite > 0) result.maxAbsError = std::numeric_limits<double>::infinity();
  result.worstRegion = worstRegionOf(over.mask, reference.width, reference.height);
  if (overToleranceMask) *overToleranceMask = std::move(over.mask);
  return result;
}

VariantRenders renderVariants(const Scene& scene, const ShadingRegistry& registry,
                              const ValidationSettings& settings) {
  VariantRenders renders;
  renders.reference = registry.find(settings.reference);
  if (!renders.reference)
    throw InputError("ValidationSettings::reference",
                     "no shading variant named '" + settings.reference + "'");
  if (!(settings.tolerance >= 0.0) || !std::isfinite(settings.tolerance))
    throw InputError("ValidationSettings::tolerance", "tolerance must be a finite number >= 0");
  for (const ShadingVariantInfo& info : registry.all()) renders.variants.push_back(&info);
  // Every trace records its samples' hits: the tie rule compares two traces sample by sample,
  // and the reference's records say which instances a failing pixel shows.
  RenderSettings render = settings.render;
  render.aovs = 0;
  if (render.integrator == Integrator::kPath) {
    renders.records.paths.reference = renders.reference;
    renders.records.paths.tieMargin = pathTieMargin(describeScene(scene).worstConditionNumber);
  }
  // The perturbed references are traced with the others (the same samples, tiles and ranks) and
  // then set apart: they are no variant of the report.
  std::vector<const ShadingVariantInfo*> traced = renders.variants;
  std::vector<ShadingVariantInfo> perturbed;
  if (render.integrator == Integrator::kPath) {
    renders.perturbation = renders.records.paths.tieMargin;
    for (int s = 1; s <= kSensitivityRenders; ++s)
      perturbed.push_back(perturbedVariantInfo(*renders.reference, renders.perturbation, s));
    for (const ShadingVariantInfo& info : perturbed) traced.push_back(&info);
    renders.records.paths.perturbed.assign(traced.end() - kSensitivityRenders, traced.end());
  }
  Renderer renderer(scene, render);
  renders.images = renderer.render(traced, &renders.records);
  const std::size_t kept = renders.variants.size();
  std::move(renders.images.begin() + kept, renders.images.end(),
            std::back_inserter(renders.perturbed));
  renders.images.resize(kept);
  PathForks& paths = renders.records.paths;
  if (paths.bounces.size() > kept) paths.bounces.resize(kept);
  if (paths.tiedPixels.size() > kept) paths.tiedPixels.resize(kept);
  paths.perturbed.clear();  // they pointed into `perturbed`
  renders.stats = renderer.stats();
  renders.threads = render.threads > 0 ? render.threads : tbb::this_task_arena::max_concurrency();
  return renders;
}

namespace {

ValidationReport reportHeader(const Scene& scene, const ValidationSettings& settings,
                              VariantRenders& renders) {
  ValidationReport report;
  report.scene = scene.path;
  report.reference = renders.reference->name;
  report.transforms = describeScene(scene);
  report.stats = renders.stats;
  report.width = report.stats.width;
  report.height = report.stats.height;
  report.spp = report.stats.spp;
  report.seed = settings.render.seed;
  report.threads = renders.threads;
  report.integrator = settings.render.integrator;
  if (report.integrator == Integrator::kPath) {
    report.maxBounces = settings.render.maxBounces;
    report.tieMargin = renders.records.paths.tieMargin;
    report.sensitivityAngle = renders.perturbation;
  }
  for (std::size_t v = 0; v < renders.variants.size(); ++v) {
    report.imageNames.push_back(renders.variants[v]->name);
    report.images.push_back(std::move(renders.images[v]));
  }
  return report;
}

// Adds the pixels over the tolerance that `excused` accepts to `ties` and compares again, the
// tie counts kept; returns how many were added.
template <class Excused>
std::uint64_t leaveOut(VariantComparison& c, const Image& reference, const Image& variant,
                       double tolerance, std::vector<std::uint8_t>& ties,
                       std::vector<std::uint8_t>& over, Excused excused) {
  std::vector<std::uint8_t> merged =
      ties.empty() ? std::vector<std::uint8_t>(over.size(), 0) : ties;
  std::uint64_t added = 0;
  for (std::size_t p = 0; p < over.size(); ++p)
    if (over[p] && !merged[p] && excused(p)) {
      merged[p] = 1;
      ++added;
    }
  if (added == 0) return 0;
  const VariantComparison before = c;
  c = compareImages(reference, variant, tolerance, merged, &over);
  c.geometricTies = before.geometricTies;
  c.pathTies = before.pathTies;
  c.sensitivityTies = before.sensitivityTies;
  c.forks = before.forks;
  ties = std::move(merged);
  return added;
}

// --integrator path: the pixels over the tolerance whose forked paths all forked at ties are left
// out as ties (VariantComparison::pathTies), and the variant's forks per bounce taken over.
void leaveOutTiedPaths(VariantComparison& c, const PathForks& paths, std::size_t v,
                       const Image& reference, const Image& variant, double tolerance,
                       std::vector<std::uint8_t>& ties, std::vector<std::uint8_t>& over) {
  const std::vector<std::uint8_t>& tied = paths.tiedPixels[v];
  c.forks = paths.bounces[v];
  c.pathTies = leaveOut(c, reference, variant, tolerance, ties, over,
                        [&](std::size_t p) { return tied[p] == PathForks::kTiedPaths; });
}

// The largest RGB difference of two images at pixel `p`; NaN where one is not finite.
double pixelDifference(const Image& a, const Image& b, std::size_t p) {
  const std::size_t channels = a.channelCount();
  double largest = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    const double d =
        std::abs(double(a.pixels[p * channels + k]) - double(b.pixels[p * channels + k]));
    if (!std::isfinite(d)) return std::numeric_limits<double>::quiet_NaN();
    largest = std::max(largest, d);
  }
  return largest;
}

// --integrator path: a pixel over the tolerance is left out (VariantComparison::sensitivityTies)
// where its difference from the reference is within the tolerance of the largest difference the
// perturbed references show there, or where each of its forked paths forked at a tie or where a
// perturbed reference's path had already left the reference's (kSensitivePaths): the reference
// itself moves that much under a rounding of its directions ("The sensitivity of a path",
// docs/design.md).
void leaveOutSensitivePixels(VariantComparison& c, const std::vector<Image>& perturbed,
                             const std::vector<std::uint8_t>& tied, const Image& reference,
                             const Image& variant, double tolerance,
                             std::vector<std::uint8_t>& ties, std::vector<std::uint8_t>& over) {
  c.sensitivityTies = leaveOut(c, reference, variant, tolerance, ties, over, [&](std::size_t p) {
    if (tied[p] == PathForks::kSensitivePaths) return true;
    double spread = 0.0;
    for (const Image& w : perturbed) {
      const double d = pixelDifference(w, reference, p);
      if (std::isfinite(d)) spread = std::max(spread, d);
    }
    const double d = pixelDifference(variant, reference, p);
    return std::isfinite(d) && d <= spread + tolerance;
  });
}

}  // namespace

ValidationReport compareVariants(const Scene& scene, const ValidationSettings& settings,
                                 VariantRenders renders) {
  ValidationReport report = reportHeader(scene, settings, renders);
  const ShadingVariantInfo& reference = *renders.reference;
  const auto ref = static_cast<std::size_t>(
      std::find(renders.variants.begin(), renders.variants.end(), &reference) -
      renders.variants.begin());
  const Image& world = report.images[ref];
  if (settings.tolerance > 0.0) {
    report.tolerance = settings.tolerance;
    report.toleranceBasis = "given (--tolerance)";
  } else {
    // Paths carry the rounding of every vertex (defaultTolerance); direct light, of one.
    const int vertices =
        report.integrator == Integrator::kPath ? settings.render.maxBounces + 1 : 1;
    report.tolerance =
        defaultTolerance(peakOf(world), highestShininess(scene),
                         report.transforms.worstConditionNumber, vertices, report.toleranceBasis);
  }
  const bool allSimilarity = report.transforms.allSimilarity();
  for (std::size_t v = 0; v < renders.variants.size(); ++v) {
    if (v == ref) continue;
    const ShadingVariantInfo& info = *renders.variants[v];
    // Only a variant that traced other geometry can see another surface through a pixel.
    std::vector<std::uint8_t> ties;
    if (info.tracesFlattenedScene != reference.tracesFlattenedScene)
      ties = geometricTies(renders.records.of(reference.tracesFlattenedScene),
                           renders.records.of(info.tracesFlattenedScene));
    std::vector<std::uint8_t> over;
    VariantComparison c = compareImages(world, report.images[v], report.tolerance, ties, &over);
    if (!renders.records.paths.bounces.empty())
      leaveOutTiedPaths(c, renders.records.paths, v, world, report.images[v], report.tolerance,
                        ties, over);
    if (!renders.perturbed.empty())
      leaveOutSensitivePixels(c, renders.perturbed, renders.records.paths.tiedPixels[v], world,
                              report.images[v], report.tolerance, ties, over);
    if (c.pixelsOverTolerance > 0)
      locateDifferences(c, scene, renders.records.of(reference.tracesFlattenedScene), world,
                        report.images[v], over);
    c.ties = std::move(ties);
    c.name = info.name;
    c.expectedEqual = info.agreement == Agreement::kAlways || allSimilarity;
    judge(c, info, report.transforms, reference.name);
    if (c.status == VariantStatus::kFail && !c.instancesOverTolerance.empty())
      c.reason += "; most of them show " + instanceLabel(c.instancesOverTolerance.front());
    report.pass = report.pass && c.status != VariantStatus::kFail;
    report.variants.push_back(std::move(c));
  }
  return report;
}

ValidationReport validateShading(const Scene& scene, const ShadingRegistry& registry,
                                 const ValidationSettings& settings) {
  return compareVariants(scene, settings, renderVariants(scene, registry, settings));
}

namespace {

// Where a variant's pixels over the tolerance are (VariantComparison).
void placesJson(nlohmann::ordered_json& v, const VariantComparison& c) {
  nlohmann::ordered_json instances = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < c.instancesOverTolerance.size() && k < kJsonInstancesListed; ++k) {
    const InstanceDifference& d = c.instancesOverTolerance[k];
    instances.push_back(
        {{"instance", d.instance},
         {"pointer", d.pointer},
         {"name", d.name},
         {"condition_number", d.conditionNumber},
         {"pixels", d.pixels},
         {"max_abs_error",
          std::isfinite(d.maxAbsError) ? nlohmann::ordered_json(d.maxAbsError) : nullptr}});
  }
  v["instances_over_tolerance"] = std::move(instances);
  v["instances_over_tolerance_total"] = c.instancesOverTolerance.size();
  v["background_pixels_over_tolerance"] = c.backgroundPixelsOverTolerance;
  const PixelRegion& r = c.worstRegion;
  v["worst_region"] = r.empty()
                          ? nlohmann::ordered_json(nullptr)
                          : nlohmann::ordered_json{
                                {"x", r.x}, {"y", r.y}, {"width", r.width}, {"height", r.height}};
}

// --integrator path: the variant's forks per bounce and its pixels of tied paths.
void pathsJson(nlohmann::ordered_json& v, const VariantComparison& c) {
  v["path_ties"] = c.pathTies;
  v["path_sensitivity_ties"] = c.sensitivityTies;
  nlohmann::ordered_json forks = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < c.forks.size(); ++k)
    forks.push_back({{"bounce", k}, {"forks", c.forks[k].forks}, {"ties", c.forks[k].ties}});
  v["forks"] = std::move(forks);
}

}  // namespace

std::string validationJson(const ValidationReport& report) {
  nlohmann::ordered_json j;
  j["scene"] = report.scene;
  j["reference"] = report.reference;
  if (!report.sceneSha256.empty()) j["scene_sha256"] = report.sceneSha256;
  j["tolerance"] = report.tolerance;
  j["tolerance_basis"] = report.toleranceBasis;
  j["pass"] = report.pass;
  j["resolution"] = {report.width, report.height};
  j["spp"] = report.spp;
  j["seed"] = report.seed;
  j["threads"] = report.threads;
  j["integrator"] = std::string(toString(report.integrator));
  if (report.integrator == Integrator::kPath) {
    j["max_bounces"] = report.maxBounces;
    j["tie_margin"] = report.tieMargin;
    j["sensitivity_angle"] = report.sensitivityAngle;
  }
  const LibraryVersions versions = libraryVersions();
  j["versions"] = {{"covariant", versions.covariant},
                   {"embree", versions.embree},
                   {"openimageio", versions.openImageIO}};
  j["transforms"] = {{"rigid", report.transforms.rigid},
                     {"similarity", report.transforms.similarity},
                     {"anisotropic", report.transforms.anisotropic},
                     {"mirror", report.transforms.mirror}};
  nlohmann::ordered_json variants = nlohmann::ordered_json::array();
  for (const VariantComparison& c : report.variants) {
    nlohmann::ordered_json v;
    v["name"] = c.name;
    v["expected"] = c.expectedEqual ? "equal" : "may-differ";
    // JSON has no infinity: an infinite error (NaN pixels) or PSNR (identical images) is null.
    v["max_abs_error"] =
        std::isfinite(c.maxAbsError) ? nlohmann::ordered_json(c.maxAbsError) : nullptr;
    v["rmse"] = c.rmse;
    v["psnr_db"] = std::isfinite(c.psnrDb) ? nlohmann::ordered_json(c.psnrDb) : nullptr;
    v["pixels_over_tolerance"] = c.pixelsOverTolerance;
    v["non_finite_pixels"] = c.nonFinitePixels;
    v["geometric_ties"] = c.geometricTies;
    v["status"] = toString(c.status);
    v["reason"] = c.reason;
    placesJson(v, c);
    if (report.integrator == Integrator::kPath) pathsJson(v, c);
    variants.push_back(std::move(v));
  }
  j["variants"] = std::move(variants);
  return j.dump(2) + "\n";
}

std::string psnrText(double psnrDb) {
  if (std::isinf(psnrDb) && psnrDb > 0) return "identical";
  return std::isnan(psnrDb) ? "NaN" : formatted("%.1f", psnrDb);
}

namespace {

// Under the table: where a failing variant fails.
std::string failurePlaces(const VariantComparison& c) {
  const std::size_t n = c.instancesOverTolerance.size();
  std::string text = c.name + " fails on " + formatCount(c.pixelsOverTolerance, "pixel");
  text += n ? formatted(
                  ", showing %zu instance%s (most pixels first; an edge pixel counts for "
                  "each instance its samples hit):\n",
                  n, n == 1 ? "" : "s")
            : ":\n";
  for (std::size_t k = 0; k < n && k < kTableInstancesListed; ++k) {
    const InstanceDifference& d = c.instancesOverTolerance[k];
    text += formatted(
        "  %-40s condition number %-9.3g %14s, largest difference %s\n", instanceLabel(d).c_str(),
        d.conditionNumber, formatCount(d.pixels, "pixel").c_str(),
        std::isfinite(d.maxAbsError) ? formatted("%.3g", d.maxAbsError).c_str() : "non-finite");
  }
  if (n > kTableInstancesListed)
    text += formatted("  and %zu more instances (--json lists %zu)\n", n - kTableInstancesListed,
                      kJsonInstancesListed);
  if (c.backgroundPixelsOverTolerance)
    text += "  " + formatCount(c.backgroundPixelsOverTolerance, "pixel") +
            " on the background (no sample hit an instance)\n";
  if (c.nonFinitePixels)
    text += "  " + formatCount(c.nonFinitePixels, "pixel") + " with a NaN or infinite difference\n";
  return text;
}

// --integrator path: per variant, the camera samples whose path first leaves the reference's at
// each bounce, its ties in parentheses, and its pixels of tied paths.
std::string forkTable(const ValidationReport& report) {
  std::string text =
      formatted("paths: samples whose path first leaves %s's at bounce k (ties), tie margin %.3g\n",
                report.reference.c_str(), report.tieMargin);
  text += formatted("%-16s", "variant");
  for (int k = 0; k <= report.maxBounces; ++k)
    text += formatted(" %16s", formatted("bounce %d", k).c_str());
  text += formatted(" %12s %10s\n", "tied pixels", "sensitive");
  for (const VariantComparison& c : report.variants) {
    text += formatted("%-16s", c.name.c_str());
    for (const BounceForks& f : c.forks) {
      const std::string cell = formatted("%llu (%llu)", static_cast<unsigned long long>(f.forks),
                                         static_cast<unsigned long long>(f.ties));
      text += formatted(" %16s", cell.c_str());
    }
    text += formatted(" %12llu %10llu\n", static_cast<unsigned long long>(c.pathTies),
                      static_cast<unsigned long long>(c.sensitivityTies));
  }
  text += formatted(
      "sensitive: pixels over the tolerance that differ from %s by no more than %s, with every "
      "bounce direction turned by %.3g, differs from itself (%d renders), or whose paths forked "
      "where a turned path had left %s's already with a ray further off\n",
      report.reference.c_str(), report.reference.c_str(), report.sensitivityAngle,
      kSensitivityRenders, report.reference.c_str());
  return text;
}

}  // namespace

std::string validationTable(const ValidationReport& report) {
  std::string text;
  char line[256];
  std::snprintf(line, sizeof line,
                "reference %s, tolerance %.3g; instances: %zu rigid, %zu similarity, %zu "
                "anisotropic, %zu mirrored\n",
                report.reference.c_str(), report.tolerance, report.transforms.rigid,
                report.transforms.similarity, report.transforms.anisotropic,
                report.transforms.mirror);
  text += line;
  text += "tolerance " + formatted("%.3g", report.tolerance) + " = " + report.toleranceBasis + "\n";
  std::snprintf(line, sizeof line, "%-16s %-10s %13s %11s %10s %10s %6s  %s\n", "variant",
                "expected", "max abs err", "rmse", "psnr dB", "over tol", "ties", "status");
  text += line;
  for (const VariantComparison& c : report.variants) {
    // A NaN or infinite difference has no size: its figures are named, not printed as inf.
    const bool finite = c.nonFinitePixels == 0;
    const std::string largest = finite ? formatted("%.3e", c.maxAbsError) : "non-finite";
    const std::string rmse = finite ? formatted("%.3e", c.rmse) : "non-finite";
    std::snprintf(line, sizeof line, "%-16s %-10s %13s %11s %10s %10llu %6llu  %s\n",
                  c.name.c_str(), c.expectedEqual ? "equal" : "may-differ", largest.c_str(),
                  rmse.c_str(), finite ? psnrText(c.psnrDb).c_str() : "non-finite",
                  static_cast<unsigned long long>(c.pixelsOverTolerance),
                  static_cast<unsigned long long>(c.geometricTies), toString(c.status));
    text += line;
  }
  if (report.integrator == Integrator::kPath) text += forkTable(report);
  for (const VariantComparison& c : report.variants)
    if (c.status == VariantStatus::kFail) text += failurePlaces(c);
  text += report.pass ? "PASS: every variant expected equal agrees with " + report.reference + "\n"
                      : "FAIL: a variant expected equal differs from " + report.reference + "\n";
  return text;
}

}  // namespace covariant
