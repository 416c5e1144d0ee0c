#include <covariant/renderer/image_output.h>
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/renderer/tone_mapping.h>
#include <covariant/util/input_error.h>
#include <covariant/util/output_file.h>

#include <gtest/gtest.h>
#include <filesystem>
#include <fstream>

#include "scratch_folder.h"
#include "test_scenes.h"

namespace covariant {
namespace {

namespace fs = std::filesystem;

class ImageOutputTest : public ::testing::Test {
 protected:
  test::ScratchFolder scratch{"image_output"};
  const fs::path folder = scratch.path;
  std::size_t entries() {
    return std::distance(fs::directory_iterator(folder), fs::directory_iterator());
  }
};

Image gradient(int w, int h, std::vector<std::string> channels) {
  Image image(w, h, std::move(channels));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (std::size_t c = 0; c < image.channelCount(); ++c)
        image.at(x, y)[c] = float(x + y + c) / float(w + h);
  return image;
}

TEST_F(ImageOutputTest, ExrKeepsFloatChannelsAndNames) {
  const Image image = gradient(8, 4, {"R", "G", "B", "N.X", "N.Y", "N.Z", "instance"});
  const std::string path = (folder / "a.exr").string();
  writeImage(image, path);
  const Image back = readImage(path);
  ASSERT_EQ(back.width, 8);
  ASSERT_EQ(back.channelCount(), 7u);
  for (const std::string& name : image.channels) {
    const int c = back.channelIndex(name);
    ASSERT_GE(c, 0) << name;
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 8; ++x)
        EXPECT_EQ(back.at(x, y)[c], image.at(x, y)[image.channelIndex(name)]);
  }
  EXPECT_EQ(entries(), 1u) << "no temporary left behind";
}

TEST_F(ImageOutputTest, PngIsSrgbEncoded) {
  Image image(2, 1, {"R", "G", "B"});
  image.at(0, 0)[0] = 0.5f;  // sRGB(0.5) = 0.7354
  image.at(1, 0)[1] = 2.0f;  // clamped
  const std::string path = (folder / "a.png").string();
  writeImage(image, path, {0.0, ToneMap::kClamp});
  const Image back = readImage(path);
  EXPECT_NEAR(back.at(0, 0)[0], 0.7354f, 1.f / 255.f);
  EXPECT_EQ(back.at(1, 0)[1], 1.f);
}

// Values from the published GLSL (KhronosGroup/ToneMapping, PBR_Neutral.md), worked by hand.
TEST(ToneMapping, PbrNeutralIsThePublishedCurve) {
  auto expectNear = [](glm::vec3 a, glm::vec3 b) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 1e-5f) << c;
  };
  expectNear(pbrNeutral({0.5f, 0.5f, 0.5f}), {0.46f, 0.46f, 0.46f});         // below the shoulder
  expectNear(pbrNeutral({0.02f, 0.5f, 0.5f}), {0.0025f, 0.4825f, 0.4825f});  // the toe
  expectNear(pbrNeutral({2.f, 1.f, 0.5f}), {0.96f, 0.5340905f, 0.3211358f});
  expectNear(pbrNeutral({100.f, 100.f, 100.f}), glm::vec3(0.9994208f));
  float previous = 0.f;
  for (float x = 0.f; x < 50.f; x += 0.01f) {  // monotone and below 1: nothing clips
    const float y = pbrNeutral(glm::vec3(x)).r;
    EXPECT_GE(y, previous);
    EXPECT_LT(y, 1.f);
    previous = y;
  }
  EXPECT_EQ(parseToneMap("pbr-neutral"), ToneMap::kPbrNeutral);
  EXPECT_EQ(parseToneMap("clamp"), ToneMap::kClamp);
  EXPECT_FALSE(parseToneMap("aces"));
}

TEST_F(ImageOutputTest, PngDefaultsToPbrNeutralAndFloatOutputsStayLinear) {
  Image image(2, 1, {"R", "G", "B", "Z"});
  image.at(0, 0)[0] = 2.f;
  image.at(0, 0)[1] = 1.f;
  image.at(0, 0)[2] = 0.5f;
  image.at(1, 0)[0] = image.at(1, 0)[1] = image.at(1, 0)[2] = 10.f;
  image.at(0, 0)[3] = 7.f;
  const std::string png = (folder / "a.png").string(), exr = (folder / "a.exr").string();
  Image colour(2, 1, {"R", "G", "B"});
  for (int x = 0; x < 2; ++x) std::copy_n(image.at(x, 0), 3, colour.at(x, 0));
  writeImage(colour, png);
  const Image back = readImage(png);
  EXPECT_NEAR(back.at(0, 0)[0], 0.9822f, 0.5f / 255.f) << "sRGB(0.96)";
  EXPECT_LT(back.at(1, 0)[0], 1.f) << "10 is not clipped";

  writeImage(image, exr);
  EXPECT_EQ(readImage(exr).pixels, image.pixels) << "float outputs untouched by default";
  writeImage(image, exr, {1.0, std::nullopt});
  const Image brighter = readImage(exr);
  EXPECT_EQ(brighter.at(0, 0)[0], 4.f) << "exposure +1 doubles";
  EXPECT_EQ(brighter.at(0, 0)[3], 7.f) << "AOV channels are not colours";
  writeImage(image, exr, {0.0, ToneMap::kPbrNeutral});
  EXPECT_NEAR(readImage(exr).at(0, 0)[1], 0.5340905f, 1e-6f) << "a tone map when asked";
}

// The library writes what `covariant render` writes: a scene's background colour is meant to be
// seen, so an 8-bit picture of it is opaque; without one, A marks the background.
TEST_F(ImageOutputTest, ASceneBackgroundIsOpaqueInAnEightBitOutput) {
  auto rendered = [](std::optional<glm::dvec3> background) {
    Scene scene = test::emptyScene(24, 16);
    scene.background = background;
    test::addInstance(scene, test::addPrototype(scene, "box", makeCube()), Affine{});
    RenderSettings settings;
    settings.spp = 1;
    return Renderer(std::move(scene), settings).render(*ShadingRegistry::builtIn().find("world"));
  };
  const std::string png = (folder / "a.png").string(), exr = (folder / "a.exr").string();
  const Image blue = rendered(glm::dvec3(0.2, 0.4, 0.6));
  writeImage(blue, png);
  const Image opaque = readImage(png);
  ASSERT_EQ(opaque.channelCount(), 3u) << "no A: the background colour shows";
  EXPECT_GT(opaque.at(0, 0)[2], opaque.at(0, 0)[0]) << "blue in the corner";
  writeImage(blue, exr);
  EXPECT_EQ(readImage(exr).channelCount(), 4u) << "an EXR keeps A, the coverage";
  writeImage(rendered(std::nullopt), png);
  const Image transparent = readImage(png);
  ASSERT_EQ(transparent.channelCount(), 4u);
  EXPECT_EQ(transparent.at(0, 0)[3], 0.f) << "no background: transparent";
}

TEST_F(ImageOutputTest, BadTargetsAreInputErrorsAndTouchNothing) {
  const fs::path existing = folder / "keep.png";
  { std::ofstream(existing) << "precious"; }
  EXPECT_THROW(checkOutputPath((folder / "missing" / "x.png").string()), InputError);
  EXPECT_THROW(checkOutputPath((folder / "x.unknownformat").string()), InputError);
  EXPECT_THROW(checkOutputPath((folder / "noextension").string()), InputError);
  EXPECT_THROW(checkOutputPath(folder.string() + "/"), InputError);
  EXPECT_THROW(checkOutputPath((folder / "x.png").string(), true), InputError) << "AOVs need EXR";
  EXPECT_THROW(writeImage(gradient(2, 2, {"R", "G", "B"}), (existing / "x.png").string()),
               InputError);
  EXPECT_EQ(test::slurp(existing), "precious");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(ImageOutputTest, AtomicTextWrite) {
  const fs::path target = folder / "stats.json";
  writeFileAtomically(target.string(), "{}\n");
  EXPECT_EQ(test::slurp(target), "{}\n");
  writeFileAtomically(target.string(), "{\"a\":1}\n");
  EXPECT_EQ(test::slurp(target), "{\"a\":1}\n");
  EXPECT_EQ(entries(), 1u);
}

}  // namespace
}  // namespace covariant
