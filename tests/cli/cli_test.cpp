// End to end: the command renders the example scenes, and bad input gives exit 2 and no file.

#include <covariant/renderer/image_output.h>
#include <covariant/renderer/renderer.h>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "cli_runner.h"

namespace covariant {
namespace {

namespace fs = std::filesystem;
using test::runCli;
using test::ScratchFolder;

const char* kMinimalScene = R"({
  "camera": {"eye": [0, 1, -5], "look_at": [0, 0, 0], "resolution": [32, 24]},
  "lights": [{"type": "directional", "direction": [0, -1, 1]}],
  "materials": {"clay": {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]}},
  "meshes": {"box": {"shape": "cube"}},
  "instances": [{"mesh": "box", "material": "clay", "transform": {"scale": [1, 0.5, 2]}}]
})";

std::vector<fs::path> exampleScenes() {
  std::vector<fs::path> scenes;
  for (const auto& entry :
       fs::directory_iterator(fs::path(COVARIANT_SOURCE_DIR) / "scenes" / "examples"))
    if (entry.path().extension() == ".json") scenes.push_back(entry.path());
  std::sort(scenes.begin(), scenes.end());
  return scenes;
}

TEST(Cli, RendersEveryExampleScene) {
  ScratchFolder scratch("cli_examples");
  const auto scenes = exampleScenes();
  ASSERT_GE(scenes.size(), 5u);
  for (const fs::path& scene : scenes) {
    SCOPED_TRACE(scene.string());
    const fs::path out = scratch.path / (scene.stem().string() + ".png");
    const auto r = runCli(
        "render '" + scene.string() + "' -o '" + out.string() + "' --resolution 64x48 --quiet",
        scratch.path);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(r.out.empty()) << "--quiet prints nothing on success: " << r.out;
    ASSERT_TRUE(fs::exists(out));
    const Image image = readImage(out.string());
    EXPECT_EQ(image.width, 64);
    EXPECT_EQ(image.height, 48);
    float brightest = 0.f;
    for (float v : image.pixels) brightest = std::max(brightest, v);
    EXPECT_GT(brightest, 0.1f) << "the scene is lit and in view";
  }
}

TEST(Cli, ShowcaseIsTheDefaultSceneAndRendersAtItsOwnResolution) {
  ScratchFolder scratch("cli_showcase");
  const fs::path scene = fs::path(COVARIANT_SOURCE_DIR) / "scenes" / "examples" / "showcase.json";
  const fs::path out = scratch.path / "showcase.exr";
  const fs::path stats = scratch.path / "stats.json";
  const auto r =
      runCli("render '" + scene.string() + "' -o '" + out.string() +
                 "' --spp 1 --aov normal,geometric-normal,depth,position,instance --stats '" +
                 stats.string() + "'",
             scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  const Image image = readImage(out.string());
  for (const char* c : {"R", "G", "B", "A", "N.X", "N.Y", "N.Z", "Ng.X", "Ng.Y", "Ng.Z", "Z", "P.X",
                        "P.Y", "P.Z", "instance"})
    EXPECT_GE(image.channelIndex(c), 0) << c;
  const auto j = nlohmann::json::parse(test::slurp(stats));
  for (const char* key :
       {"width", "height", "spp", "rays_primary", "rays_shadow", "rays_bounce", "build_seconds",
        "render_seconds", "mrays_per_second", "instances", "prototypes", "triangles_unique",
        "triangles_instanced", "peak_rss_bytes"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j.size(), 14u);
  EXPECT_EQ(j["width"], image.width);
  EXPECT_EQ(j["rays_primary"].get<long>(), long(image.width) * image.height);
  EXPECT_GT(j["rays_shadow"].get<long>(), 0);
  EXPECT_GE(j["instances"].get<long>(), 5);
  // Unit normals wherever something was hit.
  const int cN = image.channelIndex("N.X"), cI = image.channelIndex("instance");
  int hits = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const float* p = image.at(x, y);
      if (p[cI] < 0) continue;
      ++hits;
      EXPECT_NEAR(std::sqrt(p[cN] * p[cN] + p[cN + 1] * p[cN + 1] + p[cN + 2] * p[cN + 2]), 1.f,
                  1e-5f);
    }
  EXPECT_GT(hits, image.width * image.height / 4);
}

// The showcase is lit for display: at the default tone map nothing clips, and even clamped only
// the specular peaks would (well under 1% of the pixels).
// The command's defaults are the library's (RenderSettings), and its summary line counts in the
// singular for one and gives a fast build in milliseconds rather than "0.000 s".
TEST(Cli, DefaultsAreTheLibrarysAndTheSummaryReadsWell) {
  ScratchFolder scratch("cli_defaults");
  const fs::path scene = scratch.path / "one.json", out = scratch.path / "one.png";
  std::ofstream(scene) << kMinimalScene;
  const auto r =
      runCli("render '" + scene.string() + "' -o '" + out.string() + "' --stats -", scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto stats = nlohmann::json::parse(r.out);
  EXPECT_EQ(stats.at("spp"), RenderSettings{}.spp);
  EXPECT_NE(r.err.find(", 1 instance, build "), std::string::npos) << r.err;
  EXPECT_TRUE(
      std::regex_search(r.err, std::regex(R"(build [0-9.]+ (ms|s), render [0-9.]+ (ms|s))")))
      << r.err;
}

// Under --noise-threshold, --stats and the summary give the mean samples per pixel taken (the
// samples AOV's mean) beside the cap: the background stops at the first test, the box goes on.
TEST(Cli, AdaptiveSamplingReportsTheMeanSamplesTaken) {
  ScratchFolder scratch("cli_adaptive_stats");
  const fs::path scene = scratch.path / "one.json", out = scratch.path / "one.exr",
                 stats = scratch.path / "stats.json";
  std::ofstream(scene) << kMinimalScene;
  const auto r = runCli("render '" + scene.string() + "' -o '" + out.string() +
                            "' --spp 256 --noise-threshold 0.01 --aov samples --stats '" +
                            stats.string() + "'",
                        scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  const Image image = readImage(out.string());
  const int c = image.channelIndex("samples");
  ASSERT_GE(c, 0);
  double sum = 0.0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) sum += double(image.at(x, y)[c]);
  const double mean = sum / (image.width * image.height);
  const auto j = nlohmann::json::parse(test::slurp(stats));
  EXPECT_EQ(j.at("spp"), 256);
  EXPECT_NEAR(j.at("spp_mean").get<double>(), mean, 1e-9 * mean);
  EXPECT_GT(mean, 64.0);  // the minimum before the first test at T = 0.01
  EXPECT_LT(mean, 256.0);
  char expected[64];
  std::snprintf(expected, sizeof expected, ", %.1f spp (adaptive, cap 256), ", mean);
  EXPECT_NE(r.out.find(expected), std::string::npos) << r.out;
}

// The largest image --resolution allows (2^26 pixels) is checked against the memory there is
// before anything is traced: exit 3 with the figure, no file.
TEST(Cli, AnImageBeyondTheMemoryAvailableIsExitThreeWithTheFigure) {
  if (test::kAddressSanitizer) GTEST_SKIP() << "ulimit -v and AddressSanitizer exclude each other";
  ScratchFolder scratch("cli_image_memory");
  const fs::path scene = scratch.path / "one.json";
  std::ofstream(scene) << kMinimalScene;
  const auto r = runCli("render '" + scene.string() + "' -o big.png --resolution 8192x8192",
                        scratch.path, "cd '" + scratch.path.string() + "' && ulimit -v 1500000 &&");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(std::regex_search(
      r.err,
      std::regex(R"(^error: 1 image of 8192x8192 pixels and 4 channels needs about 2\.0 GiB, )"
                 R"(more than the .* available\n$)")))
      << r.err;
  EXPECT_FALSE(fs::exists(scratch.path / "big.png"));
}

TEST(Cli, ShowcaseAtDefaultsClipsNoChannel) {
  ScratchFolder scratch("cli_showcase_clip");
  const fs::path scene = fs::path(COVARIANT_SOURCE_DIR) / "scenes" / "examples" / "showcase.json";
  auto clippedFraction = [&](const std::string& args, float& brightest) {
    const fs::path out = scratch.path / "showcase.png";
    const auto r = runCli("render '" + scene.string() + "' -o '" + out.string() +
                              "' --resolution 200x150 --quiet " + args,
                          scratch.path);
    EXPECT_EQ(r.code, 0) << r.err;
    const Image image = readImage(out.string());
    int clipped = 0;
    brightest = 0.f;
    for (std::size_t p = 0; p < image.pixels.size(); p += image.channelCount()) {
      const float peak = std::max({image.pixels[p], image.pixels[p + 1], image.pixels[p + 2]});
      brightest = std::max(brightest, peak);
      clipped += peak >= 1.f;
    }
    return double(clipped) / (image.width * image.height);
  };
  float brightest = 0.f;
  EXPECT_EQ(clippedFraction("", brightest), 0.0);
  EXPECT_GT(brightest, 0.85f) << "highlights still reach near white";
  EXPECT_LT(clippedFraction("--tonemap clamp", brightest), 0.005);
  EXPECT_GT(clippedFraction("--tonemap clamp --exposure 2", brightest), 0.05)
      << "the exposure reaches the image";
}

// A plane seen from below (docs/scene-format.md, Meshes): drawn, and with two-sided shading lit
// only from the viewer's side; --one-sided shades its underside with the outward (upward) normal.
TEST(Cli, PlaneSeenFromBelowIsLitOnlyFromBelow) {
  ScratchFolder scratch("cli_two_sided");
  auto centre = [&](const std::string& lightDirection, const std::string& args) {
    const fs::path scene = scratch.path / "plane.json", out = scratch.path / "plane.exr";
    std::ofstream(scene) << R"({
      "camera": {"eye": [0.2, -3, 0.1], "look_at": [0, 0, 0], "up": [0, 0, 1],
                 "resolution": [16, 16]},
      "lights": [{"type": "directional", "direction": )"
                         << lightDirection << R"(}],
      "materials": {"clay": {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]}},
      "meshes": {"floor": {"shape": "plane"}},
      "instances": [{"mesh": "floor", "material": "clay", "transform": {"scale": 4}}]})";
    const auto r = runCli("render '" + scene.string() + "' -o '" + out.string() +
                              "' --spp 1 --quiet --aov normal " + args,
                          scratch.path);
    EXPECT_EQ(r.code, 0) << r.err;
    const Image image = readImage(out.string());
    EXPECT_NEAR(image.at(8, 8)[image.channelIndex("N.Y")], 1.f, 1e-6f) << "AOVs never flip";
    EXPECT_EQ(image.at(8, 8)[3], 1.f) << "the plane is drawn from below, even where it is dark";
    return image.at(8, 8)[0];
  };
  const std::string fromAbove = "[0, -1, 0]", fromBelow = "[0, 1, 0]";
  EXPECT_EQ(centre(fromAbove, ""), 0.f) << "no light reaches the underside";
  EXPECT_NEAR(centre(fromBelow, ""), 0.8f, 1e-5f) << "lit from the viewer's side";
  EXPECT_NEAR(centre(fromAbove, "--one-sided"), 0.8f, 1e-5f) << "one-sided: the outward normal";
  EXPECT_EQ(centre(fromBelow, "--one-sided"), 0.f);
}

// A: 0 where nothing is hit, 1 inside, the covered fraction at edges; an optional background
// colour fills R, G, B there and makes an 8-bit picture opaque.
TEST(Cli, AlphaIsCoverageAndTheBackgroundColourFillsTheRest) {
  ScratchFolder scratch("cli_alpha");
  auto render = [&](const std::string& background, const std::string& name) {
    const fs::path scene = scratch.path / "box.json", out = scratch.path / name;
    std::ofstream(scene) << R"({
      "camera": {"eye": [0, 1, -5], "look_at": [0, 0, 0], "resolution": [32, 24]},)"
                         << background << R"(
      "lights": [{"type": "directional", "direction": [0, -1, 1]}],
      "materials": {"clay": {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]}},
      "meshes": {"box": {"shape": "cube"}},
      "instances": [{"mesh": "box", "material": "clay"}]})";
    const auto r =
        runCli("render '" + scene.string() + "' -o '" + out.string() + "' --quiet", scratch.path);
    EXPECT_EQ(r.code, 0) << r.err;
    return readImage(out.string());
  };
  const Image exr = render("", "box.exr");
  ASSERT_EQ(exr.channelCount(), 4u);
  ASSERT_EQ(exr.channels[3], "A");
  int edges = 0;
  for (int y = 0; y < exr.height; ++y)
    for (int x = 0; x < exr.width; ++x) {
      const float* p = exr.at(x, y);
      EXPECT_GE(p[3], 0.f);
      EXPECT_LE(p[3], 1.f);
      if (p[3] == 0.f) {
        EXPECT_EQ(p[0] + p[1] + p[2], 0.f) << "premultiplied: nothing, black";
      }
      edges += p[3] > 0.f && p[3] < 1.f;
    }
  EXPECT_EQ(exr.at(0, 0)[3], 0.f) << "background";
  EXPECT_EQ(exr.at(16, 12)[3], 1.f) << "the box";
  EXPECT_GT(edges, 10) << "16 spp: partly covered pixels along the silhouette";
  const Image png = render("", "box.png");
  ASSERT_EQ(png.channelCount(), 4u) << "PNG holds alpha";
  EXPECT_EQ(png.at(0, 0)[3], 0.f);
  EXPECT_EQ(png.at(16, 12)[3], 1.f);

  const std::string blue = R"("background": [0.2, 0.4, 0.6],)";
  const Image coloured = render(blue, "blue.exr");
  EXPECT_FLOAT_EQ(coloured.at(0, 0)[2], 0.6f);
  EXPECT_EQ(coloured.at(0, 0)[3], 0.f) << "A stays the coverage";
  const Image opaque = render(blue, "blue.png");
  EXPECT_EQ(opaque.channelCount(), 3u) << "a background colour is meant to be seen";
  EXPECT_GT(opaque.at(0, 0)[2], opaque.at(0, 0)[0]);
}

// --aov with an 8-bit output: one picture per AOV beside the image, normals as 0.5 + 0.5 n (the
// EXR's normals), depth through a colour map with its range printed, instances in distinct
// colours, the background transparent.
TEST(Cli, AovPicturesBesideAnEightBitOutput) {
  ScratchFolder scratch("cli_aov_pictures");
  const fs::path scene = scratch.write("two.json", R"({
    "camera": {"eye": [0, 1, -6], "look_at": [0, 0, 0], "resolution": [48, 32]},
    "lights": [{"type": "directional", "direction": [0, -1, 1]}],
    "materials": {"clay": {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]}},
    "meshes": {"box": {"shape": "cube"}, "ball": {"shape": "sphere"}},
    "instances": [{"mesh": "box", "material": "clay", "transform": {"translate": [-1.5, 0, 0]}},
                  {"mesh": "ball", "material": "clay", "transform": {"translate": [1.5, 0, 2]}}]})");
  const std::string aovs = " --aov normal,depth,instance --spp 1";
  const auto r = runCli(
      "render '" + scene.string() + "' -o '" + (scratch.path / "two.png").string() + "'" + aovs,
      scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(
      std::regex_search(r.out, std::regex(R"(two\.depth\.png: depth [0-9.]+ .* to [0-9.]+)")))
      << r.out;
  ASSERT_EQ(runCli("render '" + scene.string() + "' -o '" + (scratch.path / "two.exr").string() +
                       "' --quiet" + aovs,
                   scratch.path)
                .code,
            0);
  const Image exr = readImage((scratch.path / "two.exr").string());
  const Image image = readImage((scratch.path / "two.png").string());
  EXPECT_EQ(image.channelCount(), 4u) << "the image itself keeps R, G, B, A only";
  const Image normals = readImage((scratch.path / "two.normal.png").string());
  const Image depth = readImage((scratch.path / "two.depth.png").string());
  const Image ids = readImage((scratch.path / "two.instance.png").string());
  const int n = exr.channelIndex("N.X"), id = exr.channelIndex("instance");
  std::set<std::vector<float>> idColours[2];
  for (int y = 0; y < exr.height; ++y)
    for (int x = 0; x < exr.width; ++x) {
      const float* e = exr.at(x, y);
      if (e[id] < 0) {
        EXPECT_EQ(normals.at(x, y)[3], 0.f) << "background transparent";
        continue;
      }
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(normals.at(x, y)[c], 0.5f + 0.5f * e[n + c], 0.6f / 255.f);
      idColours[int(e[id])].insert({ids.at(x, y), ids.at(x, y) + 3});
    }
  ASSERT_EQ(idColours[0].size(), 1u) << "one colour per instance";
  ASSERT_EQ(idColours[1].size(), 1u);
  EXPECT_NE(*idColours[0].begin(), *idColours[1].begin());
  // Depth: the nearer box and the farther ball get different colours.
  const float* nearPixel = depth.at(36, 16);  // +x is on the left, looking along +z
  const float* farPixel = depth.at(12, 16);
  EXPECT_EQ(exr.at(36, 16)[id], 0.f);
  EXPECT_EQ(exr.at(12, 16)[id], 1.f);
  EXPECT_GT(std::abs(nearPixel[2] - farPixel[2]) + std::abs(nearPixel[1] - farPixel[1]), 0.2f);
}

TEST(Cli, InfoCountsTransformClasses) {
  ScratchFolder scratch("cli_info");
  const auto scene = scratch.write("s.json", R"({
    "camera": {"eye": [0, 1, -5], "look_at": [0, 0, 0]},
    "meshes": {"box": {"shape": "cube"}},
    "instances": [
      {"mesh": "box", "transform": {"rotate": {"axis": [0, 1, 0], "degrees": 30}}},
      {"mesh": "box", "transform": {"scale": 2}},
      {"mesh": "box", "transform": {"scale": [1, 4, 1]}},
      {"mesh": "box", "transform": {"scale": [-1, 1, 1]}},
      {"group": [{"mesh": "box"}, {"mesh": "box", "transform": {"shear": {"xy": 1}}}]}
    ]})");
  const auto r = runCli("info '" + scene.string() + "'", scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("instances             6"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("prototypes            1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("triangles instanced   72"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rigid                 3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("similarity            1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("anisotropic           2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mirror (det < 0)      1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("worst condition       4"), std::string::npos) << r.out;
}

struct BadInput {
  const char* name;
  std::string scene;      // scene file text; empty: use the minimal scene
  std::string extraArgs;  // after the scene path
  std::regex message;     // must appear on stderr
};

TEST(Cli, BadInputExitsTwoAndLeavesNoFile) {
  const std::vector<BadInput> cases = {
      {"malformed json", "{\"camera\": {\"eye\": [0, 1, -5],\n  \"look_at\": [0, 0 0]}}", "",
       std::regex(R"(s\.json:2:\d+)")},
      {"truncated json", "{\"camera\": {\"eye\": [0, 1", "", std::regex(R"(s\.json:1:\d+)")},
      {"unknown key", R"({"camera": {"eye": [0,1,-5], "look_at": [0,0,0], "fov": 3}})", "",
       std::regex("/camera/fov")},
      {"wrong type", R"({"camera": {"eye": "up", "look_at": [0,0,0]}})", "",
       std::regex("/camera/eye")},
      {"missing mesh file",
       R"({"camera": {"eye": [0,1,-5], "look_at": [0,0,0]}, "meshes": {"m": {"file": "nope.obj"}},
         "instances": [{"mesh": "m"}]})",
       "", std::regex("nope\\.obj")},
      {"singular matrix",
       R"({"camera": {"eye": [0,1,-5], "look_at": [0,0,0]}, "meshes": {"b": {"shape": "cube"}},
         "instances": [{"mesh": "b", "transform": {"scale": [1, 0, 1]}}]})",
       "", std::regex("/instances/0/transform")},
      {"unknown mesh",
       R"({"camera": {"eye": [0,1,-5], "look_at": [0,0,0]}, "instances": [{"mesh": "ghost"}]})", "",
       std::regex("/instances/0/mesh")},
      {"bad resolution", "", "--resolution 0x10", std::regex("--resolution")},
      {"bad spp", "", "--spp 0", std::regex("--spp")},
      {"unknown shading", "", "--shading sideways", std::regex("--shading")},
      {"unknown aov", "", "--aov colour", std::regex("--aov")},
      {"unknown option", "", "--frobnicate", std::regex("frobnicate")},
  };
  ScratchFolder scratch("cli_bad");
  const fs::path keep = scratch.write("keep.png", "precious bytes");
  for (const BadInput& c : cases) {
    SCOPED_TRACE(c.name);
    const auto scene = scratch.write("s.json", c.scene.empty() ? kMinimalScene : c.scene);
    const fs::path fresh = scratch.path / "fresh.png";
    for (const fs::path& out : {fresh, keep}) {
      const auto r = runCli(
          "render '" + scene.string() + "' -o '" + out.string() + "' " + c.extraArgs, scratch.path);
      EXPECT_EQ(r.code, 2) << r.err;
      EXPECT_TRUE(std::regex_search(r.err, c.message)) << r.err;
    }
    EXPECT_FALSE(fs::exists(fresh));
    EXPECT_EQ(test::slurp(keep), "precious bytes");
  }
  // Nothing else appeared in the folder: no temporaries.
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(scratch.path))
    left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"keep.png", "s.json"}));
}

TEST(Cli, BadOutputPathsExitTwo) {
  ScratchFolder scratch("cli_out");
  const auto scene = scratch.write("s.json", kMinimalScene);
  for (const std::string& out : {(scratch.path / "no" / "such" / "x.png").string(),
                                 scratch.path.string(), (scratch.path / "x.notaformat").string()}) {
    const auto r = runCli("render '" + scene.string() + "' -o '" + out + "'", scratch.path);
    EXPECT_EQ(r.code, 2) << out << ": " << r.err;
  }
  const auto r = runCli("render '" + scene.string() + "' -o '" + (scratch.path / "x.png").string() +
                            "' --stats '" + (scratch.path / "no" / "s.json").string() + "'",
                        scratch.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(scratch.path / "x.png")) << "checked before rendering";
}

// Targets that are not regular files are never renamed over: an image refuses a pipe before
// rendering; JSON goes straight into a pipe, and through a symbolic link into the file it names.
TEST(Cli, OutputsThatAreNotRegularFiles) {
  ScratchFolder scratch("cli_special_out");
  const auto scene = scratch.write("s.json", kMinimalScene);
  const fs::path pipe = scratch.path / "pipe.png";
  ASSERT_EQ(::mkfifo(pipe.c_str(), 0600), 0);
  const auto image =
      runCli("render '" + scene.string() + "' -o '" + pipe.string() + "'", scratch.path);
  EXPECT_EQ(image.code, 2) << image.err;
  EXPECT_NE(image.err.find("is not a regular file"), std::string::npos) << image.err;
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(pipe)));

  // `--stats` through a link: the named file gets the statistics, the link stays a link.
  scratch.write("real/stats.json", "old");
  fs::create_symlink("real/stats.json", scratch.path / "stats.json");
  const auto linked =
      runCli("render '" + scene.string() + "' -o '" + (scratch.path / "x.png").string() +
                 "' --quiet --stats '" + (scratch.path / "stats.json").string() + "'",
             scratch.path);
  EXPECT_EQ(linked.code, 0) << linked.err;
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(scratch.path / "stats.json")));
  const auto stats = nlohmann::json::parse(test::slurp(scratch.path / "real" / "stats.json"));
  EXPECT_EQ(stats.at("width").get<int>(), 32);

  // `--stats` into a pipe that a reader drains: the JSON arrives whole, the pipe stays a pipe.
  const fs::path statsPipe = scratch.path / "stats.pipe";
  ASSERT_EQ(::mkfifo(statsPipe.c_str(), 0600), 0);
  auto reader = std::async(std::launch::async, [&] { return test::slurp(statsPipe); });
  const auto piped =
      runCli("render '" + scene.string() + "' -o '" + (scratch.path / "y.png").string() +
                 "' --quiet --stats '" + statsPipe.string() + "'",
             scratch.path);
  EXPECT_EQ(piped.code, 0) << piped.err;
  if (reader.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
    ADD_FAILURE() << "the command never wrote into the pipe";
    ::close(::open(statsPipe.c_str(), O_WRONLY | O_NONBLOCK));  // lets the reader finish
  }
  EXPECT_EQ(nlohmann::json::parse(reader.get()).at("height").get<int>(), 24);

  // `--json /dev/stdout` (or /dev/fd/1) with stdout redirected to a file: the JSON follows the
  // table in that file; renaming over it would have replaced the file and lost the table.
  for (const char* descriptor : {"/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"}) {
    SCOPED_TRACE(descriptor);
    const auto toStdout =
        runCli("cull '" + scene.string() + "' --json " + descriptor, scratch.path);
    EXPECT_EQ(toStdout.code, 0) << toStdout.err;
    const std::size_t table = toStdout.out.find("back-facing"),
                      json = toStdout.out.find("\"spaces\"");
    EXPECT_NE(table, std::string::npos) << toStdout.out;
    EXPECT_NE(json, std::string::npos) << toStdout.out;
    EXPECT_LT(table, json) << toStdout.out;
  }
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(statsPipe)));
}

TEST(Cli, UsageErrorsExitTwoAndHelpExitsZero) {
  ScratchFolder scratch("cli_usage");
  EXPECT_EQ(runCli("", scratch.path).code, 2);
  EXPECT_EQ(runCli("render", scratch.path).code, 2);
  EXPECT_EQ(runCli("paint x.json", scratch.path).code, 2);
  const auto help = runCli("render --help", scratch.path);
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--spp"), std::string::npos);
}

}  // namespace
}  // namespace covariant
