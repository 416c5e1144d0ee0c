// The documentation cannot rot: every JSON example in README.md and docs/*.md is loaded (scenes)
// or parsed, and every `sh` example is run against the built command.

#include <covariant/scenes/input_error.h>
#include <covariant/scenes/scene_loader.h>
#include <gtest/gtest.h>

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

// One document's shell examples, run in order in one scratch folder.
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
    if (block.language != "sh") continue;
    const fs::path script = scratch.write(".block.sh", block.text);
    const std::string command = "cd '" + scratch.path.string() + "' && PATH=\"$PWD/.bin:$PATH\" " +
                                "bash -e .block.sh >.out.txt 2>.err.txt </dev/null";
    const int status = std::system(command.c_str());
    ASSERT_EQ(status, 0) << where(block) << ": the example failed:\n"
                         << block.text << "stdout:\n"
                         << test::slurp(scratch.path / ".out.txt") << "stderr:\n"
                         << test::slurp(scratch.path / ".err.txt");
    for (const std::string& output : namedOutputs(block.text))
      EXPECT_TRUE(fs::exists(scratch.path / output))
          << where(block) << ": the example did not write " << output;
  }
}

std::vector<fs::path> documentsWithShellBlocks() {
  std::vector<fs::path> out;
  for (const fs::path& document : test::documentationFiles(kSource))
    for (const FencedBlock& block : test::readFencedBlocks(kSource, document))
      if (block.language == "sh") {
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

}  // namespace
}  // namespace covariant
