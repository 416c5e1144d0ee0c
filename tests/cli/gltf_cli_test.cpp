// The command on glTF files: render, info, cull and validate accept .gltf and .glb; a mirrored
// node is lit exactly like its unmirrored twin; bad files exit 2 naming the element and write
// nothing.

#include <covariant/renderer/image_output.h>

#include <gtest/gtest.h>
#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>
#include <regex>

#include "cli_runner.h"
#include "scenes/gltf_writer.h"

namespace covariant {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::GltfWriter;
using test::runCli;
using test::ScratchFolder;

json quat(double degrees, const glm::dvec3& axis) {
  const glm::dquat q = glm::angleAxis(glm::radians(degrees), glm::normalize(axis));
  return {q.x, q.y, q.z, q.w};
}

std::string quoted(const fs::path& p) {
  return "'" + p.string() + "'";
}

// Smooth spheres (mesh 0) and a flat-shaded cube (mesh 1) under shear, a mirror and GPU
// instancing, without camera or lights (the importer frames and lights it).
GltfWriter instancedScene() {
  GltfWriter w;
  const auto sphere = test::sphereData(24, 12);
  const auto cube = test::cubeData();
  const int clay = w.addMaterial({0.8f, 0.5f, 0.4f, 1.f}, "clay");
  w.addMesh({w.primitive(sphere.positions, sphere.indices, sphere.normals, clay)}, "ball");
  w.addMesh({w.primitive(cube.positions, cube.indices, cube.normals)}, "box");
  const int sheared = w.addNode({{"mesh", 0}, {"rotation", quat(40, {0, 0, 1})}});
  const int squash =
      w.addNode({{"children", {sheared}}, {"translation", {-3, 0, 0}}, {"scale", {1.5, 0.6, 1}}});
  const int twin =
      w.addNode({{"mesh", 1}, {"translation", {2, 0, 0}}, {"rotation", quat(30, {1, 1, 0})}});
  const int inner =
      w.addNode({{"mesh", 1}, {"translation", {2, 0, 0}}, {"rotation", quat(30, {1, 1, 0})}});
  const int mirror =
      w.addNode({{"children", {inner}}, {"scale", {-1, 1, 1}}, {"translation", {0, 0, -4}}});
  const int t = w.addVec3({{0, 0, 0}, {2.5f, 0, 0}, {5, 0, 0}});
  const int s = w.addVec3({{1, 1, 1}, {0.5f, 1.5f, 0.5f}, {1, 0.4f, 1}});
  const int row = w.addNode(
      {{"mesh", 0},
       {"translation", {-2.5, 2.5, 0}},
       {"extensions",
        {{"EXT_mesh_gpu_instancing", {{"attributes", {{"TRANSLATION", t}, {"SCALE", s}}}}}}}});
  w.setScene({squash, twin, mirror, row});
  return w;
}

float brightest(const Image& image) {
  float m = 0.f;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < 3; ++c) m = std::max(m, image.at(x, y)[c]);
  return m;
}

TEST(GltfCli, RendersGltfAndGlb) {
  ScratchFolder scratch("gltf_render");
  const GltfWriter w = instancedScene();
  for (const fs::path& model :
       {scratch.write("scene.gltf", w.gltf()), scratch.write("scene.glb", w.glb())}) {
    SCOPED_TRACE(model.string());
    const fs::path out = scratch.path / (model.extension().string().substr(1) + ".png");
    const auto r =
        runCli("render " + quoted(model) + " -o " + quoted(out) + " --resolution 64x48 --quiet",
               scratch.path);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    const Image image = readImage(out.string());
    EXPECT_EQ(image.width, 64);
    EXPECT_GT(brightest(image), 0.1f) << "framed and lit by the defaults";
  }
}

TEST(GltfCli, RendersTheExampleModelDirectly) {
  ScratchFolder scratch("gltf_example");
  const fs::path model =
      fs::path(COVARIANT_SOURCE_DIR) / "scenes" / "examples" / "gltf" / "instanced.gltf";
  const fs::path out = scratch.path / "example.png";
  const auto r =
      runCli("render " + quoted(model) + " -o " + quoted(out) + " --resolution 80x60 --quiet",
             scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(brightest(readImage(out.string())), 0.1f);
}

TEST(GltfCli, InfoAndCullReadGlb) {
  ScratchFolder scratch("gltf_info");
  const fs::path model = scratch.write("scene.glb", instancedScene().glb());
  auto r = runCli("info " + quoted(model), scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("prototypes            2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("instances             6"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mirror (det < 0)      1"), std::string::npos) << r.out;
  std::smatch instanced;
  ASSERT_TRUE(std::regex_search(r.out, instanced, std::regex(R"(triangles instanced +(\d+))")))
      << r.out;
  // Four spheres (24 x 12, less the zero-area triangles at the exact top pole) and two cubes.
  const long triangles = std::stol(instanced[1]);
  EXPECT_EQ(triangles, (24 * 12 * 2 - 24) * 4 + 12 * 2);
  const fs::path report = scratch.path / "cull.json";
  r = runCli("cull " + quoted(model) + " --json " + quoted(report), scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(test::slurp(report));
  EXPECT_EQ(j["triangles"].get<long>(), triangles);
  EXPECT_EQ(j["disagreements"].get<long>(), 0);
}

TEST(GltfCli, ValidatePassesOnImportedScenes) {
  ScratchFolder scratch("gltf_validate");
  const fs::path example =
      fs::path(COVARIANT_SOURCE_DIR) / "scenes" / "examples" / "gltf" / "instanced.gltf";
  for (const fs::path& model : {scratch.write("scene.gltf", instancedScene().gltf()), example}) {
    SCOPED_TRACE(model.string());
    const fs::path report = scratch.path / "validate.json";
    const auto r =
        runCli("validate " + quoted(model) + " --resolution 96x72 --quiet --json " + quoted(report),
               scratch.path);
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    const json j = json::parse(test::slurp(report));
    EXPECT_TRUE(j["pass"].get<bool>());
    EXPECT_GE(j["transforms"]["mirror"].get<long>(), 1);
    EXPECT_GE(j["transforms"]["anisotropic"].get<long>(), 1);
  }
}

// Two smooth ellipsoids, B the reflection of A across the plane x = 0, seen by a camera on that
// plane and lit by lights on it: the image of B is the mirror image of A's, normals included.
TEST(GltfCli, MirroredNodeIsLitExactlyLikeItsTwin) {
  ScratchFolder scratch("gltf_mirror");
  GltfWriter w;
  const auto sphere = test::sphereData(48, 24);
  w.addMesh({w.primitive(sphere.positions, sphere.indices, sphere.normals,
                         w.addMaterial({0.7f, 0.7f, 0.7f, 1.f}))});
  const json placement = {{"mesh", 0},
                          {"translation", {-1.7, 0, 0}},
                          {"rotation", quat(40, {1, 1, 0.3})},
                          {"scale", {1.2, 0.5, 0.8}}};
  const int twin = w.addNode(placement);
  const int inner = w.addNode(placement);
  const int mirror = w.addNode({{"children", {inner}}, {"scale", {-1, 1, 1}}});
  w.doc["cameras"] = {{{"type", "perspective"},
                       {"perspective", {{"yfov", 0.6}, {"znear", 0.1}, {"aspectRatio", 1.0}}}}};
  const int camera = w.addNode({{"camera", 0}, {"translation", {0, 0.4, 8}}});
  w.doc["extensions"]["KHR_lights_punctual"]["lights"] = {
      {{"type", "directional"}, {"intensity", 0.8}}, {{"type", "point"}, {"intensity", 6}}};
  const int sun = w.addNode({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}},
                             {"rotation", quat(-35, {1, 0, 0})}});
  const int lamp = w.addNode(
      {{"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}, {"translation", {0, 2.5, 2}}});
  w.setScene({twin, mirror, camera, sun, lamp});
  const fs::path model = scratch.write("twins.glb", w.glb());
  const fs::path out = scratch.path / "twins.exr";
  const auto r =
      runCli("render " + quoted(model) + " -o " + quoted(out) +
                 " --resolution 128x128 --spp 1 --aov normal,geometric-normal,instance --quiet"
                 " --integrator direct",  // exactly alike under direct light
             scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  const Image image = readImage(out.string());
  const int cN = image.channelIndex("N.X"), cNg = image.channelIndex("Ng.X"),
            cI = image.channelIndex("instance");
  ASSERT_GE(cN, 0);
  ASSERT_GE(cNg, 0);
  ASSERT_GE(cI, 0);
  int compared = 0, silhouette = 0;
  double worstColour = 0.0, worstNormal = 0.0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const float* a = image.at(x, y);
      if (a[cI] != 0.f) continue;  // A's pixels; B's are at the mirrored column
      const float* b = image.at(image.width - 1 - x, y);
      if (b[cI] != 1.f) {
        ++silhouette;
        continue;
      }
      ++compared;
      for (int c = 0; c < 3; ++c)
        worstColour = std::max(worstColour, double(std::abs(a[c] - b[c])));
      for (int base : {cN, cNg}) {
        const glm::dvec3 na(a[base], a[base + 1], a[base + 2]),
            nb(-b[base], b[base + 1], b[base + 2]);
        worstNormal = std::max(worstNormal, glm::length(na - nb));
      }
      // Outward on both: the geometric normal agrees with the smooth one.
      EXPECT_GT(a[cN] * a[cNg] + a[cN + 1] * a[cNg + 1] + a[cN + 2] * a[cNg + 2], 0.f);
      EXPECT_GT(b[cN] * b[cNg] + b[cN + 1] * b[cNg + 1] + b[cN + 2] * b[cNg + 2], 0.f);
    }
  EXPECT_GT(compared, 1000);
  EXPECT_LT(silhouette, compared / 20);
  EXPECT_LT(worstColour, 1e-4);
  EXPECT_LT(worstNormal, 1e-4);
  EXPECT_GT(brightest(image), 0.1f);
}

struct BadModel {
  const char* name;
  std::string file;  // written into the scratch folder
  std::string bytes;
  std::string pointer;  // expected after "PATH: "; empty: the message starts right after "PATH: "
  const char* reason;
};

std::vector<BadModel> badModels() {
  std::vector<BadModel> models;
  {
    GltfWriter w = instancedScene();
    w.doc["meshes"][1]["primitives"][0]["indices"] = w.addIndices({0, 1, 99});
    models.push_back({"index out of range", "bad.gltf", w.gltf(), "/meshes/1/primitives/0/indices",
                      "out of range"});
  }
  {
    const GltfWriter w = instancedScene();
    models.push_back({"uri escaping the folder", "bad.gltf",
                      w.gltfWithExternalBuffer("../outside.bin"), "/buffers/0/uri",
                      "escape the model's folder"});
  }
  {
    GltfWriter w = instancedScene();
    w.doc["nodes"][0]["children"] = {1};
    models.push_back({"recursive nodes", "bad.gltf", w.gltf(), "/nodes/0", "cycle"});
  }
  {
    GltfWriter w = instancedScene();
    w.doc["accessors"][0]["count"] = 100000;
    models.push_back({"accessor past its view", "bad.glb", w.glb(), "/accessors/0", "do not fit"});
  }
  {
    std::string glb = instancedScene().glb();
    glb[8] = char(glb[8] + 4);  // the header's total length
    models.push_back({"bad glb length", "bad.glb", glb, "", "invalid GLB"});
  }
  return models;
}

TEST(GltfCli, BadFilesExitTwoNamingTheElementAndWriteNothing) {
  for (const BadModel& bad : badModels()) {
    SCOPED_TRACE(bad.name);
    ScratchFolder scratch("gltf_bad");
    const fs::path model = scratch.write(bad.file, bad.bytes);
    const std::string location =
        model.string() + ": " + (bad.pointer.empty() ? "" : bad.pointer + ": ");
    const fs::path out = scratch.path / "out.png", report = scratch.path / "report.json";
    std::vector<std::string> commands = {"render " + quoted(model) + " -o " + quoted(out)};
    // Every command loads through the same function; one bad file checks each of them.
    if (std::string(bad.name) == "index out of range")
      commands.insert(
          commands.end(),
          {"validate " + quoted(model) + " --json " + quoted(report) + " --quiet",
           "cull " + quoted(model) + " --json " + quoted(report), "info " + quoted(model)});
    for (const std::string& command : commands) {
      SCOPED_TRACE(command);
      const auto r = runCli(command, scratch.path);
      EXPECT_EQ(r.code, 2) << r.err;
      EXPECT_NE(r.err.find("error: " + location), std::string::npos) << r.err;
      EXPECT_NE(r.err.find(bad.reason), std::string::npos) << r.err;
      EXPECT_FALSE(fs::exists(out));
      EXPECT_FALSE(fs::exists(report));
    }
  }
}

TEST(GltfCli, SceneFileReferencingABadGlbNamesBoth) {
  ScratchFolder scratch("gltf_ref");
  GltfWriter w = instancedScene();
  w.doc["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  const fs::path model = scratch.write("models/m.glb", w.glb());
  const fs::path scene =
      scratch.write("scene.json", R"({"camera": {"eye": [0, 0, 9], "look_at": [0, 0, 0]},
    "meshes": {"m": {"file": "models/m.glb"}}, "instances": [{"mesh": "m"}]})");
  const fs::path out = scratch.path / "out.png";
  const auto r = runCli("render " + quoted(scene) + " -o " + quoted(out), scratch.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(scene.string() + ":2:22: /meshes/m/file: " + model.string() + ": /nodes/0"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("not both"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace covariant

namespace covariant {
namespace {

// --gltf-scene picks another of the file's scenes; warnings (a line primitive here) go to
// stderr and do not stop the command.
TEST(GltfCli, GltfScenePicksASceneAndWarningsGoToStderr) {
  ScratchFolder scratch("gltf_scene_option");
  GltfWriter w;
  const auto cube = test::cubeData();
  nlohmann::json lines = w.primitive(cube.positions, {});
  lines["mode"] = 1;
  w.addMesh({w.primitive(cube.positions, cube.indices), lines});
  w.addNode({{"mesh", 0}});
  w.addNode({{"mesh", 0}, {"translation", {3, 0, 0}}});
  w.doc["scenes"] = {{{"nodes", {0}}}, {{"nodes", {0, 1}}}};
  w.doc["scene"] = 0;
  const fs::path model = scratch.write("two.gltf", w.gltf());
  auto r = runCli("info " + quoted(model), scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("instances             1"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("warning: " + model.string() + ": /meshes/0/primitives/1: mode 1 (LINES)"),
            std::string::npos)
      << r.err;
  r = runCli("info " + quoted(model) + " --gltf-scene 1", scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("instances             2"), std::string::npos) << r.out;

  const fs::path out = scratch.path / "out.png";
  r = runCli("render " + quoted(model) + " --gltf-scene 2 -o " + quoted(out), scratch.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(model.string() + ": scene 2 does not exist (the file has 2 scenes)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace covariant
