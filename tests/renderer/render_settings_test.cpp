#include <covariant/renderer/culling.h>
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/setting_error.h>
#include <covariant/renderer/shading_registry.h>

#include <gtest/gtest.h>
#include <type_traits>

#include "test_scenes.h"

namespace covariant {
namespace {

// A renderer made from a temporary scene owns it; one made from a scene kept elsewhere refers to
// it; a const temporary, which it could neither keep nor move, does not compile.
static_assert(std::is_constructible_v<Renderer, const Scene&, RenderSettings>);
static_assert(std::is_constructible_v<Renderer, Scene&&, RenderSettings>);
static_assert(!std::is_constructible_v<Renderer, const Scene&&, RenderSettings>);
static_assert(!std::is_copy_constructible_v<Renderer>);
// CullWorkload keeps a reference and has no owning form: temporaries are refused.
static_assert(std::is_constructible_v<CullWorkload, const Scene&>);
static_assert(!std::is_constructible_v<CullWorkload, Scene&&>);
static_assert(!std::is_constructible_v<CullWorkload, const Scene&&>);

Scene smallScene() {
  Scene scene = test::emptyScene(40, 30);
  const auto sphere = test::addPrototype(scene, "sphere", makeSphere(16, 8));
  test::addInstance(scene, sphere, Affine{test::shearMatrix(), {0.0, 0.0, 0.0}}, 1);
  return scene;
}

TEST(RendererOwnership, ATemporarySceneIsKeptByTheRenderer) {
  const ShadingRegistry registry = ShadingRegistry::builtIn();
  const Scene kept = smallScene();
  Renderer referring(kept, RenderSettings{});
  Renderer owning(smallScene(), RenderSettings{});  // the temporary is gone after this line
  const Image expected = referring.render(*registry.find("world"));
  const Image image = owning.render(*registry.find("world"));
  EXPECT_EQ(image.pixels, expected.pixels);
  EXPECT_EQ(owning.scene().instances.size(), 1u);
}

SettingError settingErrorOf(const RenderSettings& settings) {
  try {
    checkRenderSettings(settings);
  } catch (const SettingError& e) {
    return e;
  }
  ADD_FAILURE() << "the settings were accepted";
  return SettingError("", "");
}

TEST(RenderSettingsCheck, NamesTheSettingNotAnOption) {
  RenderSettings settings;
  settings.spp = 0;
  const SettingError error = settingErrorOf(settings);
  EXPECT_EQ(error.setting(), "spp");
  EXPECT_EQ(std::string(error.what()).rfind("RenderSettings::spp: ", 0), 0u) << error.what();
  EXPECT_EQ(std::string(error.what()).find("--"), std::string::npos) << error.what();
}

TEST(RenderSettingsCheck, RefusesEveryOutOfRangeMember) {
  auto with = [](auto change) {
    RenderSettings settings;
    change(settings);
    return settingErrorOf(settings).setting();
  };
  EXPECT_EQ(with([](RenderSettings& s) { s.spp = kMaxSamplesPerPixel + 1; }), "spp");
  EXPECT_EQ(with([](RenderSettings& s) { s.threads = -1; }), "threads");
  EXPECT_EQ(with([](RenderSettings& s) { s.threads = kMaxThreads + 1; }), "threads");
  EXPECT_EQ(with([](RenderSettings& s) { s.tileSize = 0; }), "tileSize");
  EXPECT_EQ(with([](RenderSettings& s) { s.width = 64, s.height = kMaxImageSide + 1; }), "height");
  EXPECT_EQ(with([](RenderSettings& s) { s.width = -4, s.height = 4; }), "width");
}

// One limit for the scene file, a glTF camera, --resolution and the settings: 2^26 pixels.
TEST(RenderSettingsCheck, RefusesMorePixelsThanTheSceneFileAllows) {
  RenderSettings settings;
  settings.width = kMaxImageSide;
  settings.height = kMaxImageSide;
  const SettingError error = settingErrorOf(settings);
  EXPECT_EQ(error.setting(), "width");
  EXPECT_NE(std::string(error.what()).find("16384x16384 is 268435456 pixels, more than 2^26"),
            std::string::npos)
      << error.what();
  settings.height = static_cast<int>(kMaxImagePixels / kMaxImageSide);
  EXPECT_NO_THROW(checkRenderSettings(settings)) << "exactly 2^26 pixels";
  Scene scene = smallScene();
  scene.camera.width = scene.camera.height = kMaxImageSide;  // built in code: no loader checked it
  EXPECT_THROW(Renderer(std::move(scene), RenderSettings{}), InputError);
}

TEST(RenderSettingsCheck, AWidthWithoutAHeightIsAnError) {
  RenderSettings settings;
  settings.width = 64;
  const SettingError error = settingErrorOf(settings);
  EXPECT_EQ(error.setting(), "height");
  EXPECT_NE(std::string(error.what()).find("64x0"), std::string::npos) << error.what();
  settings.height = 48;
  EXPECT_NO_THROW(checkRenderSettings(settings));
}

TEST(RenderSettingsCheck, TheRendererChecksBeforeAnyWork) {
  RenderSettings settings;
  settings.height = 32;  // no width: not a silent mix with the camera's 40
  EXPECT_THROW(Renderer(smallScene(), settings), SettingError);
}

}  // namespace
}  // namespace covariant
