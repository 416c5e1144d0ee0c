// The command line helps: one `error:` line for every usage error, with the nearest name for a
// typo; help shows every default and takes names from the registries; `-` is stdout for JSON.

#include <covariant/geometry/backface.h>
#include <covariant/renderer/image_output.h>
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/renderer/versions.h>

#include <gtest/gtest.h>
#include <algorithm>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace covariant {
namespace {

namespace fs = std::filesystem;
using test::runCli;
using test::ScratchFolder;

const std::string kShowcase = std::string(COVARIANT_SOURCE_DIR) + "/scenes/examples/showcase.json";

// Runs in `folder`, so that a file named "-" would land there.
test::CliResult runIn(const fs::path& folder, const std::string& args) {
  return runCli(args, folder, "cd '" + folder.string() + "' &&");
}

TEST(UsageCli, UnknownCommandSuggestsTheNearest) {
  ScratchFolder scratch("usage_command");
  const auto r = runCli("rendr", scratch.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "error: unknown command 'rendr' (did you mean 'render'?)\n");
  EXPECT_EQ(runCli("frobnicate", scratch.path).err,
            "error: unknown command 'frobnicate' (known: render, info, validate, cull, bench)\n");
}

TEST(UsageCli, UnknownOptionSuggestsTheNearest) {
  ScratchFolder scratch("usage_option");
  for (const char* args : {"render --sp 4 scene.json", "render scene.json --sp=4"}) {
    const auto r = runCli(args, scratch.path);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(r.err, "error: render: unknown option '--sp' (did you mean '--spp'?)\n") << args;
  }
  EXPECT_EQ(runCli("validate scene.json --tolerence 1", scratch.path).err,
            "error: validate: unknown option '--tolerence' (did you mean '--tolerance'?)\n");
}

TEST(UsageCli, EveryUsageErrorIsOneErrorLine) {
  ScratchFolder scratch("usage_lines");
  for (const char* args :
       {"", "render", "render a.json b.json", "render --spp many a.json", "info",
        "validate --threads", "--frobnicate", "cull a b", "render a.json --gltf-scene -3"}) {
    const auto r = runCli(args, scratch.path);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }
}

TEST(UsageCli, BadIntegratorOptionsAreOneErrorLineNamingTheOption) {
  ScratchFolder scratch("usage_integrator");
  const std::string render = "render '" + kShowcase + "' --resolution 8x6 --quiet -o x.png ";
  for (const auto& [args, option] : {std::pair{"--max-bounces -1", "--max-bounces"},
                                     {"--max-bounces 1025", "--max-bounces"},
                                     {"--max-bounces 99999999999", "--max-bounces"},
                                     {"--max-bounces many", "--max-bounces"},
                                     {"--integrator photon", "--integrator"},
                                     {"--integrator", "--integrator"}}) {
    const auto r = runIn(scratch.path, render + args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << args << ": " << r.err;
    EXPECT_NE(r.err.find(option), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(scratch.path / "x.png")) << args;
  }
  EXPECT_NE(runIn(scratch.path, render + "--integrator pth").err.find("did you mean 'path'"),
            std::string::npos);
  EXPECT_EQ(runIn(scratch.path, render + "--integrator direct --max-bounces 1024").code, 0);
}

TEST(UsageCli, HelpShowsEveryDefaultAndTheRegistriesNames) {
  ScratchFolder scratch("usage_help");
  const std::string render = runCli("render --help", scratch.path).out;
  for (const char* shown :
       {"--spp INT=16", "--threads INT=0", "--seed UINT:UINT64=0", "--shading TEXT=world",
        "--integrator TEXT=path", "--max-bounces INT=12", "default: the camera's resolution",
        "(JSON, or glTF"})
    EXPECT_NE(render.find(shown), std::string::npos) << shown << "\n" << render;
  const ShadingRegistry registry = ShadingRegistry::builtIn();
  for (const ShadingVariantInfo& variant : registry.all())
    EXPECT_NE(render.find(variant.name), std::string::npos) << variant.name;
  for (const std::string& aov : aovNames()) EXPECT_NE(render.find(aov), std::string::npos) << aov;
  for (CullSpace space : kAllCullSpaces)
    EXPECT_NE(render.find(std::string(toString(space))), std::string::npos);

  const std::string validate = runCli("validate --help", scratch.path).out;
  for (const char* shown : {"--spp INT=1", "--threads INT=0", "--tolerance FLOAT=0",
                            "default: the camera's resolution", "(JSON, or glTF"})
    EXPECT_NE(validate.find(shown), std::string::npos) << shown << "\n" << validate;
  EXPECT_NE(runCli("cull --help", scratch.path).out.find("(JSON, or glTF"), std::string::npos);
}

TEST(UsageCli, VersionNamesEmbreeAndOpenImageIO) {
  ScratchFolder scratch("usage_version");
  const LibraryVersions v = libraryVersions();
  const auto r = runCli("--version", scratch.path);
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, "covariant " + v.covariant + " (Embree " + v.embree + ", OpenImageIO " +
                       v.openImageIO + ")\n");
}

TEST(UsageCli, DashWritesEveryJsonReportToStdout) {
  ScratchFolder scratch("usage_dash");
  const std::string scene = "'" + kShowcase + "'";
  for (const std::string& args :
       {"cull " + scene + " --json -", "validate " + scene + " --resolution 24x16 --json -",
        "render " + scene + " --resolution 24x16 -o x.png --stats -"}) {
    const auto r = runIn(scratch.path, args);
    ASSERT_EQ(r.code, 0) << args << ": " << r.err;
    EXPECT_TRUE(nlohmann::json::accept(r.out)) << args << ": stdout is the JSON alone\n" << r.out;
    EXPECT_FALSE(r.err.empty()) << args << ": the command's own lines go to stderr";
    EXPECT_FALSE(fs::exists(scratch.path / "-")) << args;
  }
}

TEST(UsageCli, AovListTakesBlanksAndAll) {
  ScratchFolder scratch("usage_aov");
  const fs::path some = scratch.path / "some.exr", all = scratch.path / "all.exr";
  const std::string render = "render '" + kShowcase + "' --resolution 8x6 --spp 1 --quiet";
  ASSERT_EQ(runCli(render + " -o '" + some.string() + "' --aov 'normal, depth'", scratch.path).code,
            0);
  const Image withSome = readImage(some.string());
  EXPECT_GE(withSome.channelIndex("N.X"), 0);
  EXPECT_GE(withSome.channelIndex("Z"), 0);
  EXPECT_LT(withSome.channelIndex("instance"), 0);
  ASSERT_EQ(runCli(render + " -o '" + all.string() + "' --aov all", scratch.path).code, 0);
  for (const std::string& channel : aovChannelNames(kAllAovs))
    EXPECT_GE(readImage(all.string()).channelIndex(channel), 0) << channel;
}

// Adaptive sampling's options: each bad value is one error line at its option, exit 2, and no
// image written.
TEST(UsageCli, NoiseOptionsRefuseBadValues) {
  ScratchFolder scratch("usage_noise");
  const std::string render = "render '" + kShowcase + "' --resolution 8x6 --quiet -o out.png ";
  for (const auto& [args, error] : std::vector<std::pair<std::string, std::string>>{
           {"--noise-threshold -0.01",
            "error: --noise-threshold: the noise threshold must be between 0 (off) and 1, got "
            "-0.01\n"},
           {"--noise-threshold nan",
            "error: --noise-threshold: the noise threshold must be between 0 (off) and 1, got "
            "nan\n"},
           {"--noise-threshold 0.01x",
            "error: render: --noise-threshold: '0.01x' is not a number\n"},
           {"--time-limit 0",
            "error: --time-limit: the time limit must be a number of seconds above 0\n"},
           {"--time-limit -5",
            "error: --time-limit: the time limit must be a number of seconds above 0\n"},
           {"--min-spp -1",
            "error: --min-spp: the minimum samples per pixel (0: from the threshold) must be "
            "between 0 and 65536, got -1\n"}}) {
    const auto r = runIn(scratch.path, render + args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(r.err, error) << args;
    EXPECT_FALSE(fs::exists(scratch.path / "out.png")) << args;
  }
  const auto r = runIn(scratch.path, render + "--spp 64 --noise-threshold 0.05 --time-limit 60");
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(UsageCli, OutputFolderIsNamedAsOne) {
  ScratchFolder scratch("usage_folder");
  fs::create_directories(scratch.path / "images");
  for (const std::string folder : {"images/", "images", "new/"}) {
    const auto r = runIn(scratch.path, "render '" + kShowcase + "' -o " + folder);
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err, "error: -o: '" + folder +
                         "' names a folder; name the image file in it, e.g. -o " +
                         (fs::path(folder) / "showcase.png").string() + "\n");
  }
  EXPECT_TRUE(fs::is_empty(scratch.path / "images"));
  EXPECT_FALSE(fs::exists(scratch.path / "new"));
}

TEST(UsageCli, ResolutionTakesACapitalX) {
  ScratchFolder scratch("usage_resolution");
  const fs::path out = scratch.path / "x.png";
  const auto r = runCli(
      "render '" + kShowcase + "' --resolution 20X10 --spp 1 --quiet -o '" + out.string() + "'",
      scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  const Image image = readImage(out.string());
  EXPECT_EQ(image.width, 20);
  EXPECT_EQ(image.height, 10);
}

}  // namespace
}  // namespace covariant
