// Exact hit records and the tie rule on them, against the colour-coded witness they replace: a
// pseudo variant that shaded each sample as R = (instance mod 1024) + 1 + 1024 (triangle mod
// 4096), G = the sum of 2^(k mod 8) over the lit lights k, averaged over the pixel's samples.

#include <covariant/renderer/hit_records.h>
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/renderer/validation.h>

#include <gtest/gtest.h>

#include <algorithm>

#include "test_scenes.h"

namespace covariant {
namespace {

// The old witness's R and G of pixel p, computed from the exact records as it encoded them.
glm::vec2 oldWitnessCode(const HitRecords& records, std::size_t lights, int i, int j) {
  glm::vec2 sum(0.f);
  for (int s = 0; s < records.spp(); ++s) {
    const SampleHit& hit = records.hit(i, j, s);
    if (hit.instance == SampleHit::kMissed) continue;
    sum.x += float(hit.instance % 1024u + 1u + 1024u * (hit.primitive % 4096u));
    for (std::size_t k = 0; k < lights; ++k)
      if (records.lit(i, j, s, k)) sum.y += float(1u << (k % 8));
  }
  return sum / float(records.spp());
}

// The old tie rule: the codes differ, or a sample grazed.
std::vector<std::uint8_t> oldTies(const HitRecords& a, const HitRecords& b, std::size_t lights) {
  std::vector<std::uint8_t> ties(static_cast<std::size_t>(a.width()) * a.height(), 0);
  for (int j = 0; j < a.height(); ++j)
    for (int i = 0; i < a.width(); ++i) {
      std::uint8_t& tie = ties[static_cast<std::size_t>(j) * a.width() + i];
      tie = oldWitnessCode(a, lights, i, j) != oldWitnessCode(b, lights, i, j);
      for (int s = 0; s < a.spp(); ++s) tie |= a.hit(i, j, s).grazing || b.hit(i, j, s).grazing;
    }
  return ties;
}

// Two samples per pixel and 70 lights (two words per light set): pixel 0 agrees, pixels 1 to 4
// differ in one sample each, by instance, triangle, a light of the second word, a grazing hit.
TEST(HitRecords, AnotherInstanceTriangleOrLightSetOrAGrazingHitIsATie) {
  HitRecords a(5, 1, 2, 70), b(5, 1, 2, 70);
  ASSERT_EQ(a.litWords(), 2u);
  const std::uint64_t lit[4] = {1u << 3, 1u << 2, 1u << 3, 1u << 2};  // lights 3 and 66
  const std::uint64_t other[4] = {1u << 3, 1u << 2, 1u << 3, 0};      // light 66 off in sample 1
  const SampleHit same[2] = {{7, 11, false}, {7, 11, false}};
  for (int i = 0; i < 5; ++i) a.setPixel(i, 0, same, lit);
  const SampleHit instance[2] = {{7, 11, false}, {8, 11, false}};
  const SampleHit triangle[2] = {{7, 12, false}, {7, 11, false}};
  const SampleHit grazing[2] = {{7, 11, false}, {7, 11, true}};
  b.setPixel(0, 0, same, lit);
  b.setPixel(1, 0, instance, lit);
  b.setPixel(2, 0, triangle, lit);
  b.setPixel(3, 0, same, other);
  b.setPixel(4, 0, grazing, lit);
  EXPECT_TRUE(a.lit(0, 0, 1, 66));
  EXPECT_FALSE(a.lit(0, 0, 1, 65));
  EXPECT_FALSE(b.lit(3, 0, 1, 66));
  EXPECT_EQ(b.hit(1, 0, 1).instance, 8u);
  EXPECT_EQ(geometricTies(a, b), (std::vector<std::uint8_t>{0, 1, 1, 1, 1}));
  EXPECT_THROW(geometricTies(a, HitRecords(5, 1, 1, 70)), std::invalid_argument);
}

// 1025 cubes: instance 0 on the left (clay), instance 1024 on the right (glaze), the rest
// behind the camera. `swapped` exchanges the places of 0 and 1024 and nothing else.
Scene cubesKAndKPlus1024(bool swapped) {
  Scene scene = test::emptyScene(64, 48);
  const auto cube = test::addPrototype(scene, "cube", makeCube());
  const Affine left = translation({-1.3, 0.0, 0.0}), right = translation({1.3, 0.0, 0.0});
  test::addInstance(scene, cube, swapped ? right : left, 0);
  for (int k = 1; k < 1024; ++k) test::addInstance(scene, cube, translation({0.0, 0.0, -40.0}));
  test::addInstance(scene, cube, swapped ? left : right, 1);
  return scene;
}

struct RecordedRender {
  Image image;
  HitRecords hits;
};

RecordedRender renderRecorded(const Scene& scene, int spp) {
  RenderSettings settings;
  settings.spp = spp;
  Renderer renderer(scene, settings);
  const ShadingVariantInfo world = ShadingRegistry::builtIn().get("world");
  TraceHitRecords records;
  std::vector<Image> images = renderer.render({&world}, &records);
  return {std::move(images.front()), std::move(records.instanced)};
}

TEST(HitRecords, InstancesKAndKPlus1024OnTheSameTriangleAreTiesThatTheOldCodeMissed) {
  const RecordedRender a = renderRecorded(cubesKAndKPlus1024(false), 4);
  const RecordedRender b = renderRecorded(cubesKAndKPlus1024(true), 4);
  const std::size_t lights = cubesKAndKPlus1024(false).lights.size();
  const std::vector<std::uint8_t> exact = geometricTies(a.hits, b.hits);
  const std::vector<std::uint8_t> old = oldTies(a.hits, b.hits, lights);

  // Pixels whose every sample hit the same triangle in both, of instance k in one and k+1024 in
  // the other: the same geometry, other instances, so other materials.
  std::size_t swapped = 0;
  for (int j = 0; j < a.hits.height(); ++j)
    for (int i = 0; i < a.hits.width(); ++i) {
      bool allSwapped = true;
      for (int s = 0; s < 4; ++s) {
        const SampleHit &x = a.hits.hit(i, j, s), &y = b.hits.hit(i, j, s);
        allSwapped &= x.instance != SampleHit::kMissed && x.instance % 1024 == y.instance % 1024 &&
                      x.instance != y.instance && x.primitive == y.primitive;
      }
      if (!allSwapped) continue;
      ++swapped;
      EXPECT_EQ(oldWitnessCode(a.hits, lights, i, j), oldWitnessCode(b.hits, lights, i, j));
      EXPECT_EQ(exact[static_cast<std::size_t>(j) * a.hits.width() + i], 1) << i << "," << j;
    }
  EXPECT_GT(swapped, 200u);

  // The old code lets those pixels fail a comparison; the exact records leave them out.
  const double tolerance = 1e-4;
  EXPECT_GE(compareImages(a.image, b.image, tolerance, old).pixelsOverTolerance, swapped);
  EXPECT_EQ(compareImages(a.image, b.image, tolerance, exact).pixelsOverTolerance, 0u);
}

TEST(HitRecords, RecordWhatThePixelCentreHit) {
  const Scene scene = cubesKAndKPlus1024(false);
  RenderSettings settings;
  settings.spp = 1;
  settings.aovs = kAovInstance;
  Renderer renderer(scene, settings);
  const ShadingVariantInfo world = ShadingRegistry::builtIn().get("world");
  TraceHitRecords records;
  const Image image = std::move(renderer.render({&world}, &records).front());
  EXPECT_TRUE(records.flattened.empty());  // no variant traced the baked scene
  const int channel = image.channelIndex("instance");
  std::size_t hits = 0;
  for (int j = 0; j < image.height; ++j)
    for (int i = 0; i < image.width; ++i) {
      const SampleHit& hit = records.instanced.hit(i, j, 0);
      const float expected = hit.instance == SampleHit::kMissed ? -1.f : float(hit.instance);
      EXPECT_EQ(image.at(i, j)[channel], expected) << i << "," << j;
      hits += hit.instance != SampleHit::kMissed;
    }
  EXPECT_GT(hits, 0u);
}

// A floor (instance 0) seen from above, lit by an emitting square beyond its far edge, facing it,
// and by a uniform environment or not; `walled`, a wall out of the camera's view hides the
// emitter from the floor (and a wedge of the sky near the horizon).
Scene floorUnderAnEmitter(bool walled, bool environment) {
  Scene scene = test::emptyScene(24, 24);
  scene.camera.eye = {0.0, 6.0, -0.5};
  scene.lights.clear();
  if (environment) {
    Light sky;
    sky.type = LightType::kEnvironment;
    scene.lights.push_back(sky);
  }
  const auto plane = test::addPrototype(scene, "plane", makePlane());
  test::addInstance(scene, plane, Affine{glm::dmat3(3.0), glm::dvec3(0.0)}, 0);
  Material emitter;
  emitter.emission = glm::dvec3(4.0);
  scene.materials.push_back(emitter);
  // The square's +y face turned down (y mirrored), at y = 1 beyond the floor's edge at z = 3.
  const glm::dmat3 down(0.5, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.5);
  test::addInstance(scene, plane, Affine{down, glm::dvec3(0.0, 1.0, 8.0)},
                    std::uint32_t(scene.materials.size() - 1));
  if (walled)  // x in [-10, 10], y in [-3, 3] at z = 4
    test::addInstance(
        scene, plane,
        Affine{glm::dmat3(10.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 3.0, 0.0), glm::dvec3(0, 0, 4)}, 0);
  return scene;
}

// The share of the floor's samples with bit `bit` in their light set.
double litShare(const HitRecords& records, std::size_t bit) {
  std::size_t floor = 0, lit = 0;
  for (int j = 0; j < records.height(); ++j)
    for (int i = 0; i < records.width(); ++i)
      for (int s = 0; s < records.spp(); ++s) {
        if (records.hit(i, j, s).instance != 0) continue;
        ++floor;
        lit += records.lit(i, j, s, bit);
      }
  return floor ? double(lit) / double(floor) : -1.0;
}

// The sampled lights are in the light set, after the scene's lights: the light technique's
// sample of the area light where it reached the floor, the BRDF technique's where it reached an
// emitter or the environment; and a pixel whose emitter samples differ between two traces is a
// tie, as one whose shadow rays differ is.
TEST(HitRecords, AreaLightAndEnvironmentSamplesAreInTheLightSet) {
  for (bool environment : {false, true}) {
    SCOPED_TRACE(environment ? "with the environment" : "area light alone");
    const Scene open = floorUnderAnEmitter(false, environment);
    const Scene walled = floorUnderAnEmitter(true, environment);
    const std::size_t lights = open.lights.size();
    const RecordedRender lit = renderRecorded(open, 4), hidden = renderRecorded(walled, 4);
    ASSERT_EQ(lit.hits.litWords(), 1u);
    EXPECT_GT(litShare(lit.hits, lights), 0.9);     // the light technique reaches the floor
    EXPECT_EQ(litShare(hidden.hits, lights), 0.0);  // not through the wall
    if (environment) {
      EXPECT_GT(litShare(lit.hits, 0), 0.9);           // the environment's own sample: light 0
      EXPECT_GT(litShare(lit.hits, lights + 1), 0.9);  // BRDF rays that see the sky
      EXPECT_GT(litShare(hidden.hits, lights + 1), 0.7);
    } else {
      EXPECT_LT(litShare(lit.hits, lights + 1), 0.1);  // BRDF rays rarely reach the emitter
      EXPECT_EQ(litShare(hidden.hits, lights + 1), 0.0);
    }
    const std::vector<std::uint8_t> ties = geometricTies(lit.hits, hidden.hits);
    EXPECT_GT(std::count(ties.begin(), ties.end(), 1), std::ptrdiff_t(ties.size() / 2));
  }
}

}  // namespace
}  // namespace covariant
