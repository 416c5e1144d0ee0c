// The Embree XML scene bench hands to Embree's viewer: well formed, one <Transform> per instance
// with the instance's float matrix, one mesh per prototype (defined once, referenced after), and
// loaded by `viewer` itself when embree-tools is installed.

#include <gtest/gtest.h>

#include <cstdio>
#include <regex>
#include <sstream>
#include <vector>

#include <covariant/bench/embree_xml.h>
#include "../scratch_folder.h"
#include "test_scenes.h"

namespace covariant {
namespace {

// Interleaved prototypes (sphere, cube, sphere, ...), every class of transform.
Scene mixedScene() {
  Scene scene = test::emptyScene(32, 32);
  const auto sphere = test::addPrototype(scene, "sphere", makeSphere(8, 4));
  const auto cube = test::addPrototype(scene, "cube", makeCube());
  test::addInstance(scene, sphere, translation({-2.0, 0.0, 0.0}) * scaling({1.5, 0.6, 1.0}));
  test::addInstance(scene, cube, Affine{test::shearMatrix(), {0.0, 0.5, 0.0}}, 1);
  test::addInstance(scene, sphere, Affine{test::mirrorMatrix(), {2.0, -1.0, 1.0}});
  test::addInstance(scene, cube, rotation({0.0, 1.0, 0.0}, 25.0) * translation({4.0, 0, 0}), 1);
  return scene;
}

std::string xmlOf(const Scene& scene) {
  std::ostringstream out;
  writeEmbreeXml(scene, out);
  return out.str();
}

// Every tag closes in order: the names of the tags, or a message naming the first that does not.
std::string tagBalance(const std::string& xml) {
  static const std::regex tag(R"(<(/?)([A-Za-z_][A-Za-z0-9_]*)[^<>]*?(/?)>)");
  std::vector<std::string> open;
  for (std::sregex_iterator it(xml.begin(), xml.end(), tag), end; it != end; ++it) {
    const std::string name = (*it)[2];
    if ((*it)[3].length()) continue;  // <ref .../>
    if (!(*it)[1].length()) {
      open.push_back(name);
    } else if (open.empty() || open.back() != name) {
      return "</" + name + "> closes " + (open.empty() ? "nothing" : "<" + open.back() + ">");
    } else {
      open.pop_back();
    }
  }
  return open.empty() ? "" : "<" + open.back() + "> is never closed";
}

TEST(EmbreeXml, IsWellFormed) {
  const std::string xml = xmlOf(mixedScene());
  EXPECT_EQ(tagBalance(xml), "");
  EXPECT_NE(tagBalance("<scene><Transform></scene>"), "") << "the check can fail";
  test::ScratchFolder scratch("embree_xml_lint");
  const auto file = scratch.write("scene.xml", xml);
  if (std::system("command -v xmllint >/dev/null 2>&1") == 0) {
    EXPECT_EQ(std::system(("xmllint --noout '" + file.string() + "'").c_str()), 0);
  }
}

// The instances, in order: each matrix as written (row by row [A | t]), each prototype a mesh
// where it is first used and a reference after that.
TEST(EmbreeXml, HoldsEveryInstanceWithItsMatrixAndPrototype) {
  const Scene scene = mixedScene();
  const std::string xml = xmlOf(scene);
  static const std::regex transform(
      R"re(<Transform>\s*<AffineSpace>([^<]*)</AffineSpace>\s*<(TriangleMesh|ref) id="mesh(\d+)")re");
  std::vector<bool> seen(scene.prototypes.size(), false);
  std::size_t i = 0;
  for (std::sregex_iterator it(xml.begin(), xml.end(), transform), end; it != end; ++it, ++i) {
    ASSERT_LT(i, scene.instances.size());
    const Instance& instance = scene.instances[i];
    std::istringstream numbers((*it)[1].str());
    const glm::mat3 A(instance.worldFromObject.A);
    const glm::vec3 t(instance.worldFromObject.t);
    for (int row = 0; row < 3; ++row) {
      float m[4];
      numbers >> m[0] >> m[1] >> m[2] >> m[3];
      for (int column = 0; column < 3; ++column)
        EXPECT_EQ(m[column], A[column][row]) << "instance " << i << " row " << row;
      EXPECT_EQ(m[3], t[row]) << "instance " << i << " row " << row;
    }
    EXPECT_EQ(std::stoul((*it)[3].str()), instance.prototype) << i;
    EXPECT_EQ((*it)[2].str(), seen[instance.prototype] ? "ref" : "TriangleMesh") << i;
    seen[instance.prototype] = true;
  }
  EXPECT_EQ(i, scene.instances.size());
}

TEST(EmbreeXml, MeshesKeepTheirVerticesAndTriangles) {
  const Scene scene = mixedScene();
  const std::string xml = xmlOf(scene);
  static const std::regex mesh(
      R"re(<TriangleMesh id="mesh(\d+)">[\s\S]*?<positions>([^<]*)</positions>)re"
      R"re([\s\S]*?<triangles>([^<]*)</triangles>)re");
  std::size_t meshes = 0;
  for (std::sregex_iterator it(xml.begin(), xml.end(), mesh), end; it != end; ++it, ++meshes) {
    const TriangleMesh& m = scene.prototypes[std::stoul((*it)[1].str())].mesh;
    std::istringstream positions((*it)[2].str()), triangles((*it)[3].str());
    for (const glm::vec3& p : m.positions) {
      glm::vec3 q;
      positions >> q.x >> q.y >> q.z;
      EXPECT_EQ(q, p);
    }
    for (const glm::uvec3& tri : m.triangles) {
      glm::uvec3 u;
      triangles >> u.x >> u.y >> u.z;
      EXPECT_EQ(u, tri);
    }
  }
  EXPECT_EQ(meshes, scene.prototypes.size());
}

TEST(EmbreeXml, RefusesAnalyticSpheres) {
  Scene scene = mixedScene();
  Prototype exact;
  exact.kind = PrototypeKind::kAnalyticSphere;
  scene.prototypes.push_back(exact);
  test::addInstance(scene, static_cast<std::uint32_t>(scene.prototypes.size() - 1), Affine{});
  EXPECT_THROW(xmlOf(scene), std::invalid_argument);
}

// Embree's viewer loads and renders the file; one with a misspelt tag is refused, so the check
// can fail.
TEST(EmbreeXml, EmbreeViewerLoadsIt) {
  if (std::system("command -v viewer >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "Embree's viewer is not installed (embree-tools)";
  test::ScratchFolder scratch("embree_xml_viewer");
  const std::string xml = xmlOf(mixedScene());
  auto run = [&](const std::filesystem::path& file) {
    const std::string command = "timeout 120 viewer -i '" + file.string() +
                                "' --instancing geometry --size 16 16 --benchmark 0 1 "
                                "--threads 1 2>&1";
    std::string output;
    FILE* pipe = ::popen(command.c_str(), "r");
    char buffer[4096];
    for (std::size_t n; pipe && (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;)
      output.append(buffer, n);
    const int status = pipe ? ::pclose(pipe) : -1;
    return std::make_pair(status, output);
  };
  const auto good = run(scratch.write("scene.xml", xml));
  EXPECT_EQ(good.first, 0) << good.second;
  EXPECT_NE(good.second.find("BENCHMARK_RENDER_MRAYPS_AVG"), std::string::npos) << good.second;
  EXPECT_EQ(good.second.find("Error"), std::string::npos) << good.second;
  const std::string broken = std::regex_replace(xml, std::regex("TriangleMesh"), "TriangleMess");
  const auto bad = run(scratch.write("broken.xml", broken));
  EXPECT_NE(bad.first, 0) << bad.second;
  EXPECT_NE(bad.second.find("unknown tag: TriangleMess"), std::string::npos) << bad.second;
}

}  // namespace
}  // namespace covariant
