// End to end: `covariant validate` passes (exit 0) on every example scene, writes the documented
// JSON and the images, and refuses bad input with exit 2 before rendering; `render --shading` runs
// every variant.

#include <covariant/renderer/image_output.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>

#include "cli_runner.h"

namespace covariant {
namespace {

namespace fs = std::filesystem;
using test::runCli;
using test::ScratchFolder;

const char* kVariants[] = {"world",   "adjoint", "model",    "model-euclidean",
                           "tangent", "clip",    "flattened"};

std::vector<fs::path> exampleScenes() {
  std::vector<fs::path> scenes;
  for (const auto& entry :
       fs::directory_iterator(fs::path(COVARIANT_SOURCE_DIR) / "scenes" / "examples"))
    if (entry.path().extension() == ".json") scenes.push_back(entry.path());
  std::sort(scenes.begin(), scenes.end());
  return scenes;
}

// What coreutils' sha256sum prints for the file: 64 hex digits.
std::string sha256sum(const fs::path& file) {
  const std::string command = "sha256sum '" + file.string() + "'";
  std::FILE* pipe = popen(command.c_str(), "r");
  char digest[65] = {};
  if (!pipe) return "";
  const std::size_t read = std::fread(digest, 1, 64, pipe);
  pclose(pipe);
  return std::string(digest, read);
}

fs::path scenePath(const char* name) {
  return fs::path(COVARIANT_SOURCE_DIR) / "scenes" / "examples" / name;
}

TEST(ValidateCli, PassesOnEveryExampleScene) {
  ScratchFolder scratch("validate_examples");
  const auto scenes = exampleScenes();
  ASSERT_GE(scenes.size(), 5u);
  for (const fs::path& scene : scenes) {
    SCOPED_TRACE(scene.string());
    const fs::path json = scratch.path / (scene.stem().string() + ".json");
    const auto r = runCli("validate '" + scene.string() + "' --resolution 80x60 --spp 2 --json '" +
                              json.string() + "' --quiet",
                          scratch.path);
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    ASSERT_TRUE(fs::exists(json));
    std::ifstream in(json);
    const nlohmann::json report = nlohmann::json::parse(in);
    EXPECT_EQ(report["pass"], true);
    EXPECT_EQ(report["reference"], "world");
    EXPECT_EQ(report["scene"], scene.string());
    EXPECT_GT(report["tolerance"].get<double>(), 0.0);
    ASSERT_EQ(report["variants"].size(), 6u);
    const auto& t = report["transforms"];
    const bool allSimilarity = t["anisotropic"] == 0;
    for (const auto& v : report["variants"]) {
      const std::string name = v["name"];
      const bool naive = name == "model-euclidean" || name == "tangent";
      EXPECT_EQ(v["expected"], naive && !allSimilarity ? "may-differ" : "equal") << name;
      EXPECT_EQ(v["status"], v["expected"] == "equal" ? "pass" : "measured") << name;
      if (v["expected"] == "equal") {
        EXPECT_EQ(v["pixels_over_tolerance"], 0) << name;
      }
    }
    for (const char* name : kVariants) {
      if (std::string(name) != "world") {
        EXPECT_NE(r.out.find(name), std::string::npos) << name;
      }
    }
  }
}

TEST(ValidateCli, WritesEveryVariantImageAndHeatMap) {
  ScratchFolder scratch("validate_out_dir");
  const fs::path dir = scratch.path / "out";  // created by the command
  const auto r = runCli("validate '" + scenePath("shear.json").string() +
                            "' --resolution 48x32 --quiet --out-dir '" + dir.string() + "'",
                        scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : kVariants) {
    SCOPED_TRACE(name);
    const Image image = readImage((dir / (std::string(name) + ".png")).string());
    EXPECT_EQ(image.width, 48);
    EXPECT_EQ(image.height, 32);
    const bool reference = std::string(name) == "world";
    EXPECT_EQ(fs::exists(dir / (std::string(name) + "-diff.png")), !reference);
  }
  // The table is the result and goes to stdout even with --quiet.
  EXPECT_NE(r.out.find("PASS"), std::string::npos);
  EXPECT_NE(r.out.find("may-differ"), std::string::npos);  // shear: the naive variants
}

// The report may go into the image folder that the same run creates.
TEST(ValidateCli, JsonInsideANewOutDirIsWritten) {
  ScratchFolder scratch("validate_json_in_out_dir");
  const fs::path dir = scratch.path / "new";
  const auto r = runCli("validate '" + scenePath("rigid.json").string() +
                            "' --resolution 32x24 --quiet --out-dir '" + dir.string() +
                            "' --json '" + (dir / "report.json").string() + "'",
                        scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "world.png"));
  const nlohmann::json report = nlohmann::json::parse(test::slurp(dir / "report.json"));
  EXPECT_EQ(report.at("scene").get<std::string>(), scenePath("rigid.json").string());
  // The digest coreutils computes of the same bytes.
  EXPECT_EQ(report.at("scene_sha256").get<std::string>(), sha256sum(scenePath("rigid.json")));

  // Anywhere else inside a missing folder is still refused before rendering.
  const auto bad =
      runCli("validate '" + scenePath("rigid.json").string() +
                 "' --resolution 32x24 --quiet --out-dir '" + (scratch.path / "a").string() +
                 "' --json '" + (scratch.path / "b" / "report.json").string() + "'",
             scratch.path);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("output folder"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(scratch.path / "a"));
}

TEST(ValidateCli, ExplicitToleranceIsUsedAndTooSmallOneFails) {
  ScratchFolder scratch("validate_tolerance");
  const fs::path json = scratch.path / "r.json";
  const std::string scene = scenePath("rigid.json").string();
  auto r = runCli("validate '" + scene + "' --resolution 40x30 --tolerance 0.01 --json '" +
                      json.string() + "' --quiet",
                  scratch.path);
  EXPECT_EQ(r.code, 0) << r.err;
  std::ifstream in(json);
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(in)["tolerance"].get<double>(), 0.01);
  // A tolerance below float rounding: model's rounding now counts as a disagreement (exit 1).
  r = runCli("validate '" + scene + "' --resolution 40x30 --tolerance 1e-12 --quiet", scratch.path);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("FAIL"), std::string::npos);
}

TEST(ValidateCli, BadInputIsExitTwoAndWritesNothing) {
  ScratchFolder scratch("validate_bad");
  const std::string scene = scenePath("rigid.json").string();
  const fs::path json = scratch.path / "r.json";
  for (const std::string& args : std::vector<std::string>{
           "--tolerance -1", "--tolerance nan", "--spp 0", "--resolution 0x10", "--threads -2",
           "--json '" + (scratch.path / "missing" / "r.json").string() + "'",
           "--out-dir '" + (scratch.path / "missing" / "deeper").string() + "'"}) {
    SCOPED_TRACE(args);
    const auto r = runCli("validate '" + scene + "' --resolution 16x16 " + args, scratch.path);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_FALSE(r.err.empty());
  }
  EXPECT_EQ(runCli("validate '" + (scratch.path / "none.json").string() + "'", scratch.path).code,
            2);
  EXPECT_TRUE(fs::is_empty(scratch.path));
}

TEST(RenderCli, EveryShadingVariantRenders) {
  ScratchFolder scratch("render_variants");
  for (const char* name : kVariants) {
    SCOPED_TRACE(name);
    const fs::path out = scratch.path / (std::string(name) + ".png");
    const auto r = runCli("render '" + scenePath("mirror.json").string() + "' -o '" + out.string() +
                              "' --resolution 40x30 --quiet --shading " + name,
                          scratch.path);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(out));
  }
  const auto r = runCli("render '" + scenePath("mirror.json").string() + "' -o '" +
                            (scratch.path / "x.png").string() + "' --shading bogus",
                        scratch.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("model-euclidean"), std::string::npos) << "lists the known variants";
}

}  // namespace
}  // namespace covariant
