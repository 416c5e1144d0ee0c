#include <covariant/renderer/renderer.h>
#include <covariant/renderer/setting_error.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace covariant {

namespace {

void checkRange(const char* setting, int value, int lo, int hi, const std::string& what) {
  if (value < lo || value > hi)
    throw SettingError(setting, what + " must be between " + std::to_string(lo) + " and " +
                                    std::to_string(hi) + ", got " + std::to_string(value));
}

std::string numberText(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

void checkNoiseSettings(const RenderSettings& settings) {
  const double t = settings.noiseThreshold;
  if (!(t >= 0.0 && t <= kMaxNoiseThreshold))  // also NaN
    throw SettingError("noiseThreshold", "the noise threshold must be between 0 (off) and " +
                                             numberText(kMaxNoiseThreshold) + ", got " +
                                             numberText(t));
  checkRange("minSamples", settings.minSamples, 0, kMaxSamplesPerPixel,
             "the minimum samples per pixel (0: from the threshold)");
  if (!(settings.timeLimit >= 0.0 && std::isfinite(settings.timeLimit)))
    throw SettingError("timeLimit",
                       "the time limit must be a number of seconds above 0 (0: none), "
                       "got " +
                           numberText(settings.timeLimit));
  // Processes would run out of time in different rounds, each tile of its own.
  if (settings.timeLimit > 0.0 && settings.tiles)
    throw SettingError("timeLimit", "a time limit needs a single process (not under mpirun)");
}

}  // namespace

std::string_view toString(Integrator integrator) {
  return integrator == Integrator::kPath ? "path" : "direct";
}

std::optional<Integrator> parseIntegrator(std::string_view name) {
  for (Integrator integrator : kAllIntegrators)
    if (toString(integrator) == name) return integrator;
  return std::nullopt;
}

std::vector<std::string> integratorNames() {
  std::vector<std::string> names;
  for (Integrator integrator : kAllIntegrators) names.emplace_back(toString(integrator));
  return names;
}

void checkRenderSettings(const RenderSettings& settings) {
  checkRange("spp", settings.spp, 1, kMaxSamplesPerPixel, "samples per pixel");
  checkRange("threads", settings.threads, 0, kMaxThreads, "the thread count (0: all cores)");
  checkNoiseSettings(settings);
  checkRange("maxBounces", settings.maxBounces, 0, kMaxBounces,
             "the maximum bounces (0: direct light alone)");
  checkRange("tileSize", settings.tileSize, 1, kMaxImageSide, "the tile size");
  if ((settings.width == 0) != (settings.height == 0))
    throw SettingError(settings.width == 0 ? "width" : "height",
                       "width and height are set together (both 0: the camera's resolution), got " +
                           std::to_string(settings.width) + "x" + std::to_string(settings.height));
  if (settings.width != 0) {
    checkRange("width", settings.width, 1, kMaxImageSide, "the width");
    checkRange("height", settings.height, 1, kMaxImageSide, "the height");
    const std::string problem = imageSizeProblem(settings.width, settings.height);
    if (!problem.empty()) throw SettingError("width", "the image size " + problem);
  }
}

}  // namespace covariant
