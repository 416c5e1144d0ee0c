// End to end: `covariant cull` and `covariant render --cull`.

#include <covariant/renderer/image_output.h>

#include <gtest/gtest.h>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace covariant {
namespace {

namespace fs = std::filesystem;
using test::runCli;
using test::ScratchFolder;

const char* kClosedScene = R"({
  "camera": {"eye": [1, 2, -6], "look_at": [0, 0, 0], "resolution": [48, 36]},
  "lights": [{"type": "directional", "direction": [0.3, -1, 0.8]},
             {"type": "point", "position": [-2, 3, 3], "intensity": 10}],
  "materials": {"clay": {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]}},
  "meshes": {"box": {"shape": "cube"}, "ball": {"shape": "sphere", "segments": [24, 12]}},
  "instances": [
    {"mesh": "box", "material": "clay", "transform": [{"translate": [-1.2, 0, 0]}, {"shear": {"xy": 0.6}}]},
    {"mesh": "ball", "material": "clay", "transform": [{"translate": [1.3, 0, 0.5]}, {"scale": [-0.8, 1.2, 0.9]}]}
  ]
})";

fs::path scenePath(const char* name) {
  return fs::path(COVARIANT_SOURCE_DIR) / "scenes" / "examples" / name;
}

TEST(CullCli, ShowcaseWritesTheSpecJson) {
  ScratchFolder scratch("cull_showcase");
  const fs::path json = scratch.path / "cull.json";
  const auto r =
      runCli("cull '" + scenePath("showcase.json").string() + "' --json '" + json.string() + "'",
             scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("disagreements"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(test::slurp(json));
  for (const char* key : {"triangles", "spaces", "disagreements"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j.contains("ties"));
  EXPECT_GT(j["triangles"].get<long>(), 1000);
  EXPECT_EQ(j["disagreements"].get<long>(), 0);
  ASSERT_EQ(j["spaces"].size(), 4u);
  const char* names[] = {"modeling", "world", "viewing", "clipping"};
  const long ties = j["ties"].get<long>();
  const long back = j["spaces"][0]["back_facing"].get<long>();
  EXPECT_GT(back, 0);
  EXPECT_LT(back, j["triangles"].get<long>());
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& space = j["spaces"][k];
    EXPECT_EQ(space["name"], names[k]);
    EXPECT_GT(space["ns_per_triangle"].get<double>(), 0.0);
    EXPECT_LE(std::abs(space["back_facing"].get<long>() - back), ties);
  }
}

// --quiet prints no table: the exit code says whether the spaces agree, --json still writes.
TEST(CullCli, QuietPrintsNothingAndStillWritesTheJson) {
  ScratchFolder scratch("cull_quiet");
  const fs::path scene = scratch.path / "closed.json", json = scratch.path / "cull.json";
  std::ofstream(scene) << kClosedScene;
  const auto loud = runCli("cull '" + scene.string() + "'", scratch.path);
  ASSERT_EQ(loud.code, 0) << loud.err;
  EXPECT_NE(loud.out.find("in 2 instances"), std::string::npos) << loud.out;
  const auto r =
      runCli("cull '" + scene.string() + "' --quiet --json '" + json.string() + "'", scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(nlohmann::json::parse(test::slurp(json)).at("disagreements"), 0);
}

TEST(CullCli, AnalyticSpheresAreSkippedAndSaidSo) {
  ScratchFolder scratch("cull_spheres");
  const auto r = runCli("cull '" + scenePath("ellipsoid_exact.json").string() + "'", scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("analytic-sphere"), std::string::npos) << r.out;
}

TEST(CullCli, BadInputExitsTwo) {
  ScratchFolder scratch("cull_bad");
  const fs::path scene = scratch.write("closed.json", kClosedScene);
  EXPECT_EQ(runCli("cull", scratch.path).code, 2);
  EXPECT_EQ(runCli("cull '" + (scratch.path / "missing.json").string() + "'", scratch.path).code,
            2);
  const auto badJson = runCli("cull '" + scene.string() + "' --json '" +
                                  (scratch.path / "no/such/dir/c.json").string() + "'",
                              scratch.path);
  EXPECT_EQ(badJson.code, 2) << badJson.err;
  const fs::path out = scratch.path / "out.png";
  const auto badSpace =
      runCli("render '" + scene.string() + "' -o '" + out.string() + "' --cull clip --quiet",
             scratch.path);
  EXPECT_EQ(badSpace.code, 2);
  EXPECT_NE(badSpace.err.find("--cull"), std::string::npos) << badSpace.err;
  EXPECT_NE(badSpace.err.find("unknown space 'clip' (did you mean 'clipping'?)"), std::string::npos)
      << badSpace.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CullCli, CulledRenderOfClosedMeshesEqualsThePlainOne) {
  ScratchFolder scratch("cull_render");
  const fs::path scene = scratch.write("closed.json", kClosedScene);
  const fs::path plainPath = scratch.path / "plain.exr";
  const auto plain = runCli(
      "render '" + scene.string() + "' -o '" + plainPath.string() + "' --aov instance --quiet",
      scratch.path);
  ASSERT_EQ(plain.code, 0) << plain.err;
  const Image expected = readImage(plainPath.string());
  for (const char* space : {"modeling", "world", "viewing", "clipping"}) {
    SCOPED_TRACE(space);
    const fs::path out = scratch.path / (std::string(space) + ".exr");
    const auto r = runCli("render '" + scene.string() + "' -o '" + out.string() +
                              "' --aov instance --quiet --cull " + space,
                          scratch.path);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(readImage(out.string()).pixels, expected.pixels);
  }
}

}  // namespace
}  // namespace covariant
