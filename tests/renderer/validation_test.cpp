// validate as a library: the comparison, the tie rule, the JSON, and the command's exit code with
// a deliberately wrong variant registered only here.

#include <covariant/renderer/difference_heat_map.h>
#include <covariant/renderer/image_output.h>
#include <covariant/renderer/validation.h>
#include <covariant/report/validate_run.h>
#include <covariant/util/input_error.h>

#include <gtest/gtest.h>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_scenes.h"

namespace covariant {
namespace {

namespace fs = std::filesystem;

Scene everyTransformClass() {
  Scene scene = test::emptyScene(96, 72);
  scene.camera.eye = {0.0, 4.0, -10.0};
  const auto cube = test::addPrototype(scene, "cube", makeCube());
  const auto sphere = test::addPrototype(scene, "sphere", makeSphere(24, 12));
  const auto ground = test::addPrototype(scene, "ground", makePlane());
  test::addInstance(scene, ground, Affine{glm::dmat3(8.0), {0.0, -1.5, 0.0}});
  test::addInstance(scene, cube, rotation({0.0, 1.0, 0.0}, 25.0) * translation({-3.0, 0.0, 0.0}));
  test::addInstance(scene, sphere, translation({-1.0, 0.0, 1.0}) * scaling({1.5, 0.6, 1.0}), 1);
  test::addInstance(scene, cube, Affine{test::shearMatrix(), {1.5, 0.0, 0.0}});
  test::addInstance(scene, sphere, Affine{test::mirrorMatrix(), {3.5, 0.0, 1.0}}, 1);
  return scene;
}

Scene similaritiesOnly() {
  Scene scene = test::emptyScene(64, 48);
  const auto sphere = test::addPrototype(scene, "sphere", makeSphere(24, 12));
  const auto cube = test::addPrototype(scene, "cube", makeCube());
  test::addInstance(scene, sphere, translation({-1.2, 0.0, 0.0}) * scaling(glm::dvec3(0.8)), 1);
  test::addInstance(scene, cube,
                    translation({1.2, 0.0, 0.0}) * rotation({1.0, 1.0, 0.0}, 30.0) *
                        Affine{glm::dmat3(-0.6), glm::dvec3(0.0)});  // a mirrored similarity
  return scene;
}

const VariantComparison& find(const ValidationReport& report, const std::string& name) {
  for (const VariantComparison& c : report.variants)
    if (c.name == name) return c;
  throw std::runtime_error("no variant " + name);
}

// A variant that is world with every colour scaled: wrong, but claims to agree always.
ShadingVariantInfo scaledWorld(const std::string& name, float factor, bool flattened) {
  ShadingVariantInfo world = ShadingRegistry::builtIn().get("world");
  auto create = world.create;
  struct Scaled final : ShadingVariant {
    std::unique_ptr<ShadingVariant> inner;
    float factor = 1.f;
    glm::vec3 shade(const SurfacePoint& p, LightVisibility& v) const override {
      return inner->shade(p, v) * factor;
    }
    BounceSample sampleBounce(const SurfacePoint& p, const BounceRandom& u) const override {
      return inner->sampleBounce(p, u);
    }
  };
  world.name = name;
  world.agreement = Agreement::kAlways;
  world.tracesFlattenedScene = flattened;
  world.create = [create, factor](const ShadingContext& context) {
    auto scaled = std::make_unique<Scaled>();
    scaled->inner = create(context);
    scaled->factor = factor;
    return std::unique_ptr<ShadingVariant>(std::move(scaled));
  };
  return world;
}

TEST(Validation, EveryBuiltInVariantAgreesOnEveryTransformClass) {
  const ValidationReport report =
      validateShading(everyTransformClass(), ShadingRegistry::builtIn(), {});
  EXPECT_TRUE(report.pass);
  EXPECT_EQ(report.reference, "world");
  EXPECT_EQ(report.transforms.anisotropic, 3u);
  EXPECT_EQ(report.transforms.mirror, 1u);
  ASSERT_EQ(report.variants.size(), 6u);  // every variant but world
  ASSERT_EQ(report.images.size(), 7u);
  for (const VariantComparison& c : report.variants) {
    SCOPED_TRACE(c.name);
    const bool naive = c.name == "model-euclidean" || c.name == "tangent";
    EXPECT_EQ(c.expectedEqual, !naive);
    EXPECT_EQ(c.status, naive ? VariantStatus::kMeasured : VariantStatus::kPass);
    if (naive) {
      EXPECT_GT(c.pixelsOverTolerance, 0u);  // measured: they do differ here
      // The reason names what makes them differ: the scene's three anisotropic instances.
      EXPECT_NE(c.reason.find("3 instances are anisotropic"), std::string::npos) << c.reason;
    } else {
      EXPECT_EQ(c.pixelsOverTolerance, 0u);
      EXPECT_LT(c.maxAbsError, report.tolerance);
    }
    if (c.name != "flattened") {
      EXPECT_EQ(c.geometricTies, 0u);  // same trace as world
    }
  }
  // The ties are rare: silhouettes, creases and shadow edges, not whole surfaces.
  EXPECT_LT(find(report, "flattened").geometricTies, 96u * 72u / 50u);
}

// A point light in the plane of a face leaves n.l at 0 up to each variant's rounding. A
// reflectance that jumps there (a specular term switched on at n.l > 0) made clip fail on such
// a face with a broad highlight; the continuous one agrees.
TEST(Validation, ALightInThePlaneOfAFaceIsNoDisagreement) {
  Scene scene = test::emptyScene(64, 48);
  scene.camera.eye = {0.0, 1.0, -5.0};
  scene.materials[1].shininess = 1.0;
  Light inPlane;
  inPlane.type = LightType::kPoint;
  inPlane.position = {1.0, 2.0, -2.0};  // on the plane z = -2 of the box's front face
  inPlane.intensity = 5.0;
  scene.lights = {inPlane};
  const auto cube = test::addPrototype(scene, "cube", makeCube());
  test::addInstance(scene, cube, scaling({1.0, 0.5, 2.0}), 1);
  const ValidationReport report = validateShading(scene, ShadingRegistry::builtIn(), {});
  EXPECT_TRUE(report.pass);
  for (const char* name : {"adjoint", "model", "clip", "flattened"})
    EXPECT_EQ(find(report, name).pixelsOverTolerance, 0u) << name;
}

TEST(Validation, NaiveVariantsAreExpectedEqualWhenEveryInstanceIsASimilarity) {
  const ValidationReport report =
      validateShading(similaritiesOnly(), ShadingRegistry::builtIn(), {});
  EXPECT_TRUE(report.pass);
  for (const VariantComparison& c : report.variants) {
    EXPECT_TRUE(c.expectedEqual) << c.name;
    EXPECT_EQ(c.status, VariantStatus::kPass) << c.name;
    EXPECT_EQ(c.pixelsOverTolerance, 0u) << c.name;
  }
}

TEST(Validation, AWrongVariantClaimingAgreementFails) {
  ShadingRegistry registry = ShadingRegistry::builtIn();
  ShadingVariantInfo wrongNormals =
      ShadingRegistry::builtIn().get("tangent");  // the classic bug, claiming kAlways
  wrongNormals.name = "wrong-normals";
  wrongNormals.agreement = Agreement::kAlways;
  registry.add(wrongNormals);
  registry.add(scaledWorld("slightly-bright", 1.001f, false));
  registry.add(scaledWorld("baked-and-dim", 0.999f, true));
  const ValidationReport report = validateShading(everyTransformClass(), registry, {});
  EXPECT_FALSE(report.pass);
  for (const char* name : {"wrong-normals", "slightly-bright", "baked-and-dim"}) {
    const VariantComparison& c = find(report, name);
    EXPECT_EQ(c.status, VariantStatus::kFail) << name;
    EXPECT_GT(c.pixelsOverTolerance, 100u) << name;
    EXPECT_NE(c.reason.find(std::to_string(c.pixelsOverTolerance) + " pixels differ"),
              std::string::npos)
        << c.reason;
  }
  EXPECT_EQ(find(report, "model").status, VariantStatus::kPass);
}

TEST(Validation, DefaultToleranceFollowsTheImageRange) {
  Scene scene = similaritiesOnly();
  for (Light& light : scene.lights) light.intensity *= 0.25;  // every pixel below 1
  ValidationReport report = validateShading(scene, ShadingRegistry::builtIn(), {});
  std::string basis;
  // Brightest channel below 1, phong shininess 40, similarities (condition number 1).
  EXPECT_DOUBLE_EQ(report.tolerance, defaultTolerance(0.5, 40.0, 1.0, 1, basis));
  EXPECT_NE(report.toleranceBasis.find("(s 40 + 1) + 4 min(cond 1, 1e3)"), std::string::npos)
      << report.toleranceBasis;
  EXPECT_LT(report.tolerance, 2.0 * kDefaultRelativeTolerance);
  for (Light& light : scene.lights) light.intensity *= 32.0;
  report = validateShading(scene, ShadingRegistry::builtIn(), {});
  EXPECT_GT(report.tolerance, 2.0 * kDefaultRelativeTolerance);
  EXPECT_TRUE(report.pass);
  ValidationSettings settings;
  settings.tolerance = 0.25;
  report = validateShading(scene, ShadingRegistry::builtIn(), settings);
  EXPECT_DOUBLE_EQ(report.tolerance, 0.25);
  EXPECT_EQ(report.toleranceBasis, "given (--tolerance)");
}

Image constant(int w, int h, float value) {
  Image image(w, h, {"R", "G", "B"});
  std::fill(image.pixels.begin(), image.pixels.end(), value);
  return image;
}

TEST(CompareImages, CountsPixelsOverToleranceAndExcludesTies) {
  const Image a = constant(8, 4, 0.5f);
  VariantComparison same = compareImages(a, a, 1e-4);
  EXPECT_EQ(same.maxAbsError, 0.0);
  EXPECT_EQ(same.rmse, 0.0);
  EXPECT_TRUE(std::isinf(same.psnrDb));
  EXPECT_EQ(same.pixelsOverTolerance, 0u);

  Image b = a;
  b.at(3, 2)[1] += 0.01f;  // one channel of one pixel
  b.at(5, 1)[0] += 0.01f;
  b.at(5, 1)[2] += 0.01f;  // two channels of another: still one pixel
  b.at(0, 0)[0] += 5e-5f;  // under the tolerance
  const VariantComparison two = compareImages(a, b, 1e-4);
  EXPECT_EQ(two.pixelsOverTolerance, 2u);
  EXPECT_NEAR(two.maxAbsError, 0.01, 1e-6);
  EXPECT_NEAR(two.rmse, std::sqrt((3 * 1e-4 + 25e-10) / (32.0 * 3.0)), 1e-6);
  EXPECT_NEAR(two.psnrDb, 20.0 * std::log10(1.0 / two.rmse), 1e-6);

  std::vector<std::uint8_t> ties(32, 0);
  ties[2 * 8 + 3] = 1;
  const VariantComparison one = compareImages(a, b, 1e-4, ties);
  EXPECT_EQ(one.geometricTies, 1u);
  EXPECT_EQ(one.pixelsOverTolerance, 1u);
  // RMSE over the 31 compared pixels only.
  EXPECT_NEAR(one.rmse, std::sqrt((2 * 1e-4 + 25e-10) / (31.0 * 3.0)), 1e-6);
}

TEST(CompareImages, NonFiniteVariantPixelsFail) {
  const Image a = constant(4, 4, 0.25f);
  Image b = a;
  b.at(1, 1)[0] = std::nanf("");
  b.at(2, 3)[2] = INFINITY;
  const VariantComparison c = compareImages(a, b, 1e-4);
  EXPECT_GE(c.pixelsOverTolerance, 1u);
  EXPECT_TRUE(std::isinf(c.maxAbsError));
}

TEST(ValidationJson, HasTheSpecFields) {
  const ValidationReport report =
      validateShading(similaritiesOnly(), ShadingRegistry::builtIn(), {});
  const nlohmann::json j = nlohmann::json::parse(validationJson(report));
  for (const char* key :
       {"scene", "reference", "tolerance", "tolerance_basis", "pass", "resolution", "spp", "seed",
        "threads", "versions", "transforms", "variants"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["resolution"], nlohmann::json::array({64, 48}));
  EXPECT_EQ(j["spp"], 1);
  EXPECT_GE(j["threads"].get<int>(), 1);
  for (const char* key : {"covariant", "embree", "openimageio"})
    EXPECT_FALSE(j["versions"][key].get<std::string>().empty()) << key;
  for (const char* key : {"rigid", "similarity", "anisotropic", "mirror"})
    EXPECT_TRUE(j["transforms"].contains(key)) << key;
  ASSERT_EQ(j["variants"].size(), 6u);
  for (const nlohmann::json& v : j["variants"]) {
    for (const char* key : {"name", "expected", "max_abs_error", "rmse", "psnr_db",
                            "pixels_over_tolerance", "geometric_ties", "status", "reason"})
      EXPECT_TRUE(v.contains(key)) << key;
    EXPECT_FALSE(v.contains("pass"));  // a variant that differs is "measured", not "pass"
    EXPECT_EQ(v["status"], "pass");    // similarities only: every variant is expected equal
    EXPECT_TRUE(v["expected"] == "equal" || v["expected"] == "may-differ");
    EXPECT_TRUE(v["psnr_db"].is_null() || v["psnr_db"].is_number());
  }
  EXPECT_EQ(j["reference"], "world");
  EXPECT_EQ(j["pass"], true);
}

struct Scratch {
  fs::path path =
      fs::temp_directory_path() / ("covariant_validation_" + std::to_string(::getpid()));
  Scratch() {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Scratch() { fs::remove_all(path); }
};

std::string sceneFile(const char* name) {
  return std::string(COVARIANT_SOURCE_DIR) + "/scenes/examples/" + name;
}

TEST(ValidateCommand, ReturnsOneWhenAVariantExpectedEqualDiffers) {
  Scratch scratch;
  Cluster single;
  ShadingRegistry registry = ShadingRegistry::builtIn();
  registry.add(scaledWorld("slightly-bright", 1.001f, false));
  ValidateOptions options;
  options.scene = sceneFile("shear.json");
  options.width = 64;
  options.height = 48;
  options.quiet = true;
  options.json = (scratch.path / "report.json").string();
  options.outDir = (scratch.path / "images").string();
  std::FILE* out = std::tmpfile();
  EXPECT_EQ(runValidateCommand(options, registry, single, out), 1);
  std::fclose(out);
  // Written anyway, so that the failure can be looked at.
  std::ifstream in(options.json);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["pass"], false);
  for (const char* name : {"world", "model", "slightly-bright"})
    EXPECT_TRUE(fs::exists(scratch.path / "images" / (std::string(name) + ".png"))) << name;
  EXPECT_TRUE(fs::exists(scratch.path / "images" / "slightly-bright-diff.png"));
  EXPECT_FALSE(fs::exists(scratch.path / "images" / "world-diff.png"));

  out = std::tmpfile();
  EXPECT_EQ(runValidateCommand(options, ShadingRegistry::builtIn(), single, out), 0);
  std::fclose(out);
}

TEST(ValidateCommand, ChecksOutputsBeforeRendering) {
  Scratch scratch;
  Cluster single;
  ValidateOptions options;
  options.scene = sceneFile("rigid.json");
  options.width = 16;
  options.height = 16;
  options.json = (scratch.path / "missing-folder" / "report.json").string();
  bool rendered = false;
  options.progress = [&rendered](double) { rendered = true; };
  std::FILE* out = std::tmpfile();
  EXPECT_THROW(runValidateCommand(options, ShadingRegistry::builtIn(), single, out), InputError);
  EXPECT_FALSE(rendered);
  options.json.clear();
  options.outDir = (scratch.path / "a" / "b").string();  // parent missing
  EXPECT_THROW(runValidateCommand(options, ShadingRegistry::builtIn(), single, out), InputError);
  EXPECT_FALSE(rendered);
  options.outDir.clear();
  options.tolerance = -1.0;
  EXPECT_THROW(runValidateCommand(options, ShadingRegistry::builtIn(), single, out), InputError);
  std::fclose(out);
  EXPECT_TRUE(fs::is_empty(scratch.path));
}

TEST(DifferenceHeatMap, WritesAColourPngOfTheImageSize) {
  Scratch scratch;
  const Image a = constant(20, 10, 0.5f);
  Image b = a;
  b.at(4, 4)[0] += 0.1f;
  const std::string path = (scratch.path / "diff.png").string();
  writeDifferenceHeatMap(a, b, 1e-4, path);
  const Image heat = readImage(path);
  EXPECT_EQ(heat.width, 20);
  EXPECT_EQ(heat.height, 10);
  ASSERT_EQ(heat.channelCount(), 3u);
  // Exact agreement is the dark end of the map, a difference of 1e3 tolerances is bright.
  const float* same = heat.at(0, 0);
  const float* hot = heat.at(4, 4);
  EXPECT_LT(same[0] + same[1] + same[2], 0.1f);
  EXPECT_GT(hot[0] + hot[1] + hot[2], 1.0f);
}

}  // namespace
}  // namespace covariant
