#pragma once

// Renders a scene in every built-in shading variant and compares each pixel that covers
// instance 0 with what it should show at the object-space point it hit: the tests of colours
// computed at the hit (vertex colours, textures) that must be the same in every variant.

#include <covariant/renderer/renderer.h>
#include <covariant/renderer/shading_registry.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace covariant::test {

struct HitComparison {
  std::string variant;
  int compared = 0;    // pixels of instance 0 that `expected` did not skip
  double worst = 0.0;  // the largest channel difference among them
};

// `expected(p)` is the linear RGB a pixel whose hit is object-space point p must show, or
// nullopt to skip it; instance 0 has matrix `m`.
template <typename Expected>
std::vector<HitComparison> compareAtHits(const Scene& scene, const Affine& m,
                                         const Expected& expected) {
  RenderSettings settings;
  settings.spp = 1;  // the colour of the pixel centre, where the AOVs are
  settings.aovs = kAovPosition | kAovInstance;
  Renderer renderer(scene, settings);
  const Affine objectFromWorld = inverse(m);
  const ShadingRegistry registry = ShadingRegistry::builtIn();  // .all() of a temporary dangles
  std::vector<HitComparison> out;
  for (const ShadingVariantInfo& variant : registry.all()) {
    const Image image = renderer.render(variant);
    const int cP = image.channelIndex("P.X"), cI = image.channelIndex("instance");
    HitComparison result{variant.name};
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const float* px = image.at(x, y);
        if (px[cI] != 0.f) continue;
        const std::optional<glm::dvec3> want =
            expected(objectFromWorld.applyPoint(glm::dvec3(px[cP], px[cP + 1], px[cP + 2])));
        if (!want) continue;
        ++result.compared;
        for (int c = 0; c < 3; ++c)
          result.worst = std::max(result.worst, std::abs(double(px[c]) - (*want)[c]));
      }
    out.push_back(result);
  }
  return out;
}

}  // namespace covariant::test
