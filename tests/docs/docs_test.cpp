// The documentation cannot rot: every JSON example in README.md and docs/*.md is loaded (scenes)
// or parsed, and every `sh` example is run against the built command, every `python` example
// with the built module.

#include <covariant/scenes/scene_loader.h>
#include <covariant/util/input_error.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "cli/cli_runner.h"
#include "markdown_blocks.h"
#include "scratch_folder.h"

namespace covariant {
namespace {

namespace fs = std::filesystem;
using test::FencedBlock;

const fs::path kSource = COVARIANT_SOURCE_DIR;
// Scene examples are loaded as if they were files here, so that relative mesh paths resolve.
const fs::path kExamples = kSource / "scenes" / "examples";

std::string where(const FencedBlock& block) {
  return block.document.string() + ":" + std::to_string(block.line);
}

class JsonBlock : public ::testing::TestWithParam<FencedBlock> {};

TEST_P(JsonBlock, LoadsOrParses) {
  const FencedBlock& block = GetParam();
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(block.text);
  } catch (const nlohmann::json::exception& e) {
    FAIL() << where(block) << ": not JSON: " << e.what();
  }
  if (!json.is_object() || !json.contains("camera")) return;  // not a scene: parsing is enough
  const std::string name = block.fileName.empty() ? block.testName() + ".json" : block.fileName;
  try {
    const Scene scene = loadSceneFromString(block.text, (kExamples / name).string());
    EXPECT_FALSE(scene.instances.empty()) << where(block) << ": a scene example draws nothing";
  } catch (const std::exception& e) {
    FAIL() << where(block) << ": the scene does not load: " << e.what();
  }
}

std::string blockName(const ::testing::TestParamInfo<FencedBlock>& info) {
  return info.param.testName();
}

INSTANTIATE_TEST_SUITE_P(Docs, JsonBlock,
                         ::testing::ValuesIn(test::documentationBlocks(kSource, "json")),
                         blockName);

// The files a command line says it writes: the word after -o, --output, --json, --stats,
// --out-dir, --plot or --report, unless it is "-" (stdout).
std::vector<std::string> namedOutputs(const std::string& script) {
  static const std::set<std::string> kOutputOptions = {
      "-o", "--output", "--json", "--stats", "--out-dir", "--plot", "--report"};
  std::vector<std::string> outputs;
  std::istringstream words(script);
  std::string previous, word;
  while (words >> word) {
    if (kOutputOptions.count(previous) && word != "-") outputs.push_back(word);
    previous = word;
  }
  return outputs;
}

// How a block of `language` runs in the scratch folder, or "" for a block that is not run.
std::string runnerOf(const std::string& language) {
  if (language == "sh") return "PATH=\"$PWD/.bin:$PATH\" bash -e .block.sh";
#ifdef COVARIANT_PYTHON_COMMAND
  // Debian's python3 with the built package (python/CMakeLists.txt), whatever python3 PATH has.
  if (language == "python") return COVARIANT_PYTHON_COMMAND " .block.py";
#endif
  return {};
}

// One document's shell and Python examples, run in the order written in one scratch folder.
class ShellBlocks : public ::testing::TestWithParam<fs::path> {};

TEST_P(ShellBlocks, Run) {
  const fs::path& document = GetParam();
  // The mpirun examples: CI runs as root, which Open MPI refuses unless told.
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  test::ScratchFolder scratch("docs_" + fs::path(document).stem().string());
  fs::create_directory_symlink(kSource / "scenes", scratch.path / "scenes");
  fs::create_directories(scratch.path / ".bin");
  fs::create_symlink(COVARIANT_CLI, scratch.path / ".bin" / "covariant");
  std::vector<FencedBlock> blocks = test::readFencedBlocks(kSource, document);
  for (const FencedBlock& block : blocks)
    if (block.language == "json" && !block.fileName.empty())
      scratch.write(block.fileName, block.text);
  for (const FencedBlock& block : blocks) {
    const std::string runner = runnerOf(block.language);
    if (block.language == "python" && runner.empty())
      GTEST_SKIP() << "no Python module in this build: its examples cannot run";
    if (runner.empty()) continue;
    scratch.write(".block." + std::string(block.language == "sh" ? "sh" : "py"), block.text);
    const std::string command =
        "cd '" + scratch.path.string() + "' && " + runner + " >.out.txt 2>.err.txt </dev/null";
    const int status = std::system(command.c_str());
    ASSERT_EQ(status, 0) << where(block) << ": the example failed:\n"
                         << block.text << "stdout:\n"
                         << test::slurp(scratch.path / ".out.txt") << "stderr:\n"
                         << test::slurp(scratch.path / ".err.txt");
    if (block.language != "sh") continue;
    for (const std::string& output : namedOutputs(block.text))
      EXPECT_TRUE(fs::exists(scratch.path / output))
          << where(block) << ": the example did not write " << output;
  }
}

std::vector<fs::path> documentsWithShellBlocks() {
  std::vector<fs::path> out;
  for (const fs::path& document : test::documentationFiles(kSource))
    for (const FencedBlock& block : test::readFencedBlocks(kSource, document))
      if (block.language == "sh" || block.language == "python") {
        out.push_back(document);
        break;
      }
  return out;
}

std::string documentName(const ::testing::TestParamInfo<fs::path>& info) {
  std::string name = info.param.string();
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Docs, ShellBlocks, ::testing::ValuesIn(documentsWithShellBlocks()),
                         documentName);

// The first scene of docs/scene-format.md is what a newcomer must be able to write from the
// documentation alone: a named, sheared, nested group, a point light and a phong material. Its
// commands run in Docs/ShellBlocks; here, what it holds and that the output shown is the output.
class FirstScene : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const FencedBlock& block : test::readFencedBlocks(kSource, "docs/scene-format.md")) {
      if (block.fileName == "my-scene.json") scene_ = block.text;
      if (block.language == "text" && block.text.rfind("bounds min", 0) == 0 && info_.empty())
        info_ = block.text;
    }
    ASSERT_FALSE(scene_.empty()) << "docs/scene-format.md has no my-scene.json block";
  }
  std::string scene_, info_;
};

TEST_F(FirstScene, HasANamedShearedNestedGroupAPointLightAndAPhongMaterial) {
  const Scene scene = loadSceneFromString(scene_, (kExamples / "my-scene.json").string());
  bool point = false, phong = false, namedShearedNested = false;
  for (const Light& light : scene.lights) point |= light.type == LightType::kPoint;
  for (const Material& material : scene.materials) phong |= material.type == MaterialType::kPhong;
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const glm::dmat3& A = scene.instances[i].worldFromObject.A;
    const glm::dmat3 G = glm::transpose(A) * A;  // a shear has off-diagonal metric terms
    const bool sheared =
        std::abs(G[0][1]) > 1e-6 || std::abs(G[0][2]) > 1e-6 || std::abs(G[1][2]) > 1e-6;
    const std::string names = scene.nameOf(i);
    namedShearedNested |= sheared && std::count(names.begin(), names.end(), '>') >= 2;
  }
  EXPECT_TRUE(point);
  EXPECT_TRUE(phong);
  EXPECT_TRUE(namedShearedNested) << "no sheared leaf inside two named groups";
}

TEST_F(FirstScene, TheInfoShownIsTheInfoPrinted) {
  ASSERT_FALSE(info_.empty()) << "docs/scene-format.md shows no info --instances output";
  test::ScratchFolder scratch("docs_first_scene");
  scratch.write("my-scene.json", scene_);
  const auto r = test::runCli(
      "info '" + (scratch.path / "my-scene.json").string() + "' --instances", scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_GE(r.out.size(), info_.size());
  EXPECT_EQ(r.out.substr(r.out.size() - info_.size()), info_) << r.out;
}

}  // namespace
}  // namespace covariant
