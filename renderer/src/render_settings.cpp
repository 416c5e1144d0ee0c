#include <covariant/renderer/renderer.h>
#include <covariant/renderer/setting_error.h>

#include <string>

namespace covariant {

namespace {

void checkRange(const char* setting, int value, int lo, int hi, const std::string& what) {
  if (value < lo || value > hi)
    throw SettingError(setting, what + " must be between " + std::to_string(lo) + " and " +
                                    std::to_string(hi) + ", got " + std::to_string(value));
}

}  // namespace

void checkRenderSettings(const RenderSettings& settings) {
  checkRange("spp", settings.spp, 1, kMaxSamplesPerPixel, "samples per pixel");
  checkRange("threads", settings.threads, 0, kMaxThreads, "the thread count (0: all cores)");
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
