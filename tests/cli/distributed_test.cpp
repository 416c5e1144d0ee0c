// `mpirun -n N covariant render|validate`: the same bytes as one process for any rank and
// thread count, no shared file system needed, and the faults (a rank that cannot load, a rank
// killed, Ctrl-C on mpirun, a rank of another version) stop every rank with nothing written.

#include <covariant/renderer/image_output.h>

#include <gtest/gtest.h>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "child_process.h"
#include "cli_runner.h"

namespace covariant {
namespace {

namespace fs = std::filesystem;
using test::ChildGuard;
using test::CliResult;
using test::folderListing;
using test::kAddressSanitizer;
using test::runCli;
using test::ScratchFolder;

const fs::path kScenes = fs::path(COVARIANT_SOURCE_DIR) / "scenes" / "examples";

// A render that takes many minutes on any number of ranks.
const char* kLongScene = R"({
  "camera": {"eye": [0, 1, -5], "look_at": [0, 0, 0], "resolution": [4096, 4096]},
  "lights": [{"type": "directional", "direction": [0, -1, 1]}],
  "meshes": {"ball": {"shape": "sphere", "segments": [64, 32]}},
  "instances": [{"mesh": "ball", "transform": {"scale": [2, 1, 1]}}]
})";

class Distributed : public ::testing::Test {
 protected:
  // CI runs as root; the ranks outnumber the cores. Open MPI's own libraries leak what they
  // allocate at start-up, which LeakSanitizer would report at every rank's exit.
  static void SetUpTestSuite() {
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    const char* lsan = std::getenv("LSAN_OPTIONS");
    const std::string options = std::string(lsan ? lsan : "") + (lsan ? ":" : "") +
                                "suppressions=" + COVARIANT_SOURCE_DIR +
                                "/tests/cli/openmpi.lsan.supp";
    setenv("LSAN_OPTIONS", options.c_str(), 1);
  }
  static std::string mpirun(int ranks) {
    return std::string("'") + COVARIANT_MPIEXEC + "' --oversubscribe -n " + std::to_string(ranks);
  }
  // `args` on `ranks` ranks (0: one process, no mpirun).
  static CliResult run(int ranks, const std::string& args, const fs::path& scratch) {
    return runCli(args, scratch, ranks == 0 ? std::string() : mpirun(ranks));
  }
  // Rank 0 runs `args`; rank 1 runs them through `prefix` (env, a shell).
  static CliResult runSecondRankVia(const std::string& prefix, const std::string& args,
                                    const fs::path& scratch) {
    return runCli(args, scratch,
                  mpirun(1) + " '" + COVARIANT_CLI + "' " + args + " : -n 1 " + prefix);
  }
};

std::string quoted(const fs::path& path) {
  return "'" + path.string() + "'";
}

void expectSamePixels(const fs::path& expected, const fs::path& actual) {
  const Image a = readImage(expected.string()), b = readImage(actual.string());
  EXPECT_EQ(a.channels, b.channels);
  EXPECT_EQ(a.width, b.width);
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  std::size_t differing = 0;
  for (std::size_t k = 0; k < a.pixels.size(); ++k)
    if (std::memcmp(&a.pixels[k], &b.pixels[k], sizeof(float)) != 0) ++differing;
  EXPECT_EQ(differing, 0u) << actual << " differs from " << expected;
}

// Every channel of every pixel (EXR with all AOVs: the header holds the time of writing, so the
// pixels are compared), and the PNG byte for byte, on 2 and 3 ranks with 1 and 2 threads.
TEST_F(Distributed, RenderIsTheSameAsOneProcess) {
  ScratchFolder scratch("distributed_render");
  const std::string common =
      " --spp 16 --resolution 56x40 --quiet --aov normal,geometric-normal,depth,position,instance";
  // The last two draw light samples per camera sample (an environment, emitting meshes).
  for (const fs::path& scene :
       {kScenes / "showcase.json", kScenes / "obj_mesh.json", kScenes / "gltf" / "instanced.gltf",
        kScenes / "environment.json", kScenes / "area_light.json"}) {
    SCOPED_TRACE(scene.string());
    const fs::path single = scratch.path / "single.exr";
    CliResult r =
        run(0, "render " + quoted(scene) + " -o " + quoted(single) + common, scratch.path);
    ASSERT_EQ(r.code, 0) << r.err;
    for (const auto& [ranks, threads] : {std::pair{2, "1"}, std::pair{3, "2"}}) {
      SCOPED_TRACE(std::to_string(ranks) + " ranks of " + threads + " threads");
      const fs::path distributed = scratch.path / "distributed.exr";
      r = run(ranks,
              "render " + quoted(scene) + " -o " + quoted(distributed) + common + " --threads " +
                  threads,
              scratch.path);
      ASSERT_EQ(r.code, 0) << r.err;
      expectSamePixels(single, distributed);
    }
  }
  // The PNG: 200x150 has partial tiles in both directions; the showcase's own 800x600 took
  // three quarters of the test's time under the sanitizers.
  const fs::path scene = kScenes / "showcase.json", single = scratch.path / "single.png";
  const std::string png = " --spp 16 --resolution 200x150 --quiet -o ";
  ASSERT_EQ(run(0, "render " + quoted(scene) + png + quoted(single), scratch.path).code, 0);
  for (int ranks : {2, 3}) {
    const fs::path distributed = scratch.path / ("ranks" + std::to_string(ranks) + ".png");
    const CliResult r =
        run(ranks, "render " + quoted(scene) + png + quoted(distributed), scratch.path);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(test::slurp(distributed), test::slurp(single)) << ranks << " ranks";
  }
}

// Adaptive path tracing on 1, 2 and 3 ranks of 1 or 2 threads: each tile decided alone with its
// halo stops its pixels after the same samples as the whole image in one process, through several
// bounces (the global-illumination example: walls that light each other, a sky).
TEST_F(Distributed, AdaptiveRenderIsTheSameAsOneProcess) {
  ScratchFolder scratch("distributed_adaptive");
  const fs::path single = scratch.path / "single.exr",
                 distributed = scratch.path / "distributed.exr";
  const fs::path singleStats = scratch.path / "single.json",
                 distributedStats = scratch.path / "distributed.json";
  using Runs = std::vector<std::pair<int, std::string>>;
  for (const auto& [scene, threshold, runs] :
       {std::tuple{kScenes / "global_illumination.json", "0.05",
                   Runs{{1, "2"}, {2, "1"}, {3, "2"}}},
        std::tuple{kScenes / "showcase.json", "0.01", Runs{{3, "2"}}}}) {
    SCOPED_TRACE(scene.string());
    const std::string common = " --integrator path --max-bounces 6 --spp 128 --noise-threshold " +
                               std::string(threshold) +
                               " --resolution 48x36 --quiet --aov samples,variance,albedo";
    CliResult r = run(0,
                      "render " + quoted(scene) + " -o " + quoted(single) + common + " --stats " +
                          quoted(singleStats),
                      scratch.path);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto stats = nlohmann::json::parse(test::slurp(singleStats));
    EXPECT_LT(stats.at("spp_mean").get<double>(), 120.0) << "adaptive sampling stopped nothing";
    EXPECT_GT(stats.at("rays_bounce").get<long>(), 0);
    for (const auto& [ranks, threads] : runs) {
      SCOPED_TRACE(std::to_string(ranks) + " ranks of " + threads + " threads");
      r = run(ranks,
              "render " + quoted(scene) + " -o " + quoted(distributed) + common + " --threads " +
                  threads + " --stats " + quoted(distributedStats),
              scratch.path);
      ASSERT_EQ(r.code, 0) << r.err;
      expectSamePixels(single, distributed);
      // Each rank counts the samples of its own tiles' pixels, not of their halos.
      EXPECT_EQ(nlohmann::json::parse(test::slurp(distributedStats)).at("spp_mean"),
                stats.at("spp_mean"));
    }
  }
  const fs::path scene = kScenes / "showcase.json";
  CliResult r = run(2, "render " + quoted(scene) + " -o " + quoted(distributed) + " --time-limit 9",
                    scratch.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("error: --time-limit: a time limit needs a single process"),
            std::string::npos)
      << r.err;
}

// validate on 2 and 3 ranks: the ranks share the work, and the JSON report and every variant's
// image and heat map are the same bytes as one process's.
TEST_F(Distributed, ValidateIsTheSameAsOneProcess) {
  ScratchFolder scratch("distributed_validate");
  const std::string common = " --spp 16 --resolution 48x32";
  for (const fs::path& scene : {kScenes / "showcase.json", kScenes / "nested_groups.json",
                                kScenes / "gltf" / "instanced.gltf"}) {
    SCOPED_TRACE(scene.string());
    auto validate = [&](int ranks, const std::string& threads) {
      const fs::path folder = scratch.path / ("ranks" + std::to_string(ranks));
      const CliResult r =
          run(ranks,
              "validate " + quoted(scene) + common + " --threads " + threads + " --out-dir " +
                  quoted(folder) + " --json " +
                  quoted(scratch.path / ("ranks" + std::to_string(ranks) + ".json")),
              scratch.path);
      EXPECT_EQ(r.code, 0) << r.err;
      const std::string shared = ", " + std::to_string(ranks) + " ranks, parallel efficiency";
      EXPECT_EQ(r.out.find(shared) != std::string::npos, ranks > 0) << r.out;
      return folder;
    };
    const fs::path single = validate(0, "2");
    const std::vector<std::string> files = folderListing(single);
    ASSERT_FALSE(files.empty());
    for (const auto& [ranks, threads] : {std::pair{2, "1"}, std::pair{3, "2"}}) {
      SCOPED_TRACE(std::to_string(ranks) + " ranks");
      const fs::path folder = validate(ranks, threads);
      ASSERT_EQ(folderListing(folder), files);
      for (const std::string& file : files)
        EXPECT_EQ(test::slurp(folder / file), test::slurp(single / file)) << file;
      auto report = [&](int r) {
        auto j = nlohmann::json::parse(
            test::slurp(scratch.path / ("ranks" + std::to_string(r) + ".json")));
        j.erase("threads");  // the threads of one rank
        return j;
      };
      EXPECT_EQ(report(ranks), report(0));
    }
    fs::remove_all(scratch.path / "ranks0");
    fs::remove_all(scratch.path / "ranks2");
    fs::remove_all(scratch.path / "ranks3");
  }
}

// validate --integrator path on 2 and 3 ranks: each rank compares the paths of the tiles it
// rendered, and the flattened trace hands every tile to the rank that kept its reference paths
// (otherwise `flattened` would fork at the camera on that tile). The counts add up to one
// process's: the same JSON (forks per bounce, path_ties), text table, page's "Paths" table and
// images.
TEST_F(Distributed, PathValidateIsTheSameAsOneProcess) {
  ScratchFolder scratch("distributed_path_validate");
  const fs::path scene = kScenes / "showcase.json";
  auto name = [](int ranks) { return "ranks" + std::to_string(ranks); };
  // The table printed after the first line (which has the times and the ranks).
  auto validate = [&](int ranks, const std::string& threads) {
    const CliResult r = run(ranks,
                            "validate " + quoted(scene) +
                                " --integrator path --max-bounces 3 --spp 4 --resolution 48x32"
                                " --threads " +
                                threads + " --out-dir " + quoted(scratch.path / name(ranks)) +
                                " --json " + quoted(scratch.path / (name(ranks) + ".json")) +
                                " --report " + quoted(scratch.path / (name(ranks) + ".html")),
                            scratch.path);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.out.substr(std::min(r.out.size(), r.out.find('\n')));
  };
  auto report = [&](int ranks) {
    auto j = nlohmann::json::parse(test::slurp(scratch.path / (name(ranks) + ".json")));
    j.erase("threads");  // the threads of one rank
    return j;
  };
  auto pathsTable = [&](int ranks) {
    const std::string page = test::slurp(scratch.path / (name(ranks) + ".html"));
    const std::size_t begin = page.find("<table id=\"paths\">");
    return begin == std::string::npos ? std::string()
                                      : page.substr(begin, page.find("</table>", begin) - begin);
  };
  const std::string table = validate(0, "2");
  const nlohmann::json one = report(0);
  ASSERT_FALSE(pathsTable(0).empty());
  std::uint64_t naiveForks = 0;  // so that the sums are not all zero
  for (const auto& variant : one.at("variants"))
    if (variant.at("name") == "tangent")
      for (const auto& bounce : variant.at("forks")) naiveForks += bounce.at("forks").get<int>();
  EXPECT_GT(naiveForks, 100u);
  const std::vector<std::string> files = folderListing(scratch.path / name(0));
  for (const auto& [ranks, threads] : {std::pair{2, "1"}, std::pair{3, "2"}}) {
    SCOPED_TRACE(std::to_string(ranks) + " ranks");
    EXPECT_EQ(validate(ranks, threads), table);
    EXPECT_EQ(report(ranks), one);
    EXPECT_EQ(pathsTable(ranks), pathsTable(0));
    ASSERT_EQ(folderListing(scratch.path / name(ranks)), files);
    for (const std::string& file : files)
      EXPECT_EQ(test::slurp(scratch.path / name(ranks) / file),
                test::slurp(scratch.path / name(0) / file))
          << file;
  }
}

// No shared file system: rank 1 starts in an empty folder, where neither the scene nor its OBJ
// mesh exists under the relative path both ranks are given, and renders the same bytes.
TEST_F(Distributed, RankNeedsNoFiles) {
  ScratchFolder scratch("distributed_no_files");
  const fs::path files = scratch.path / "files", empty = scratch.path / "empty";
  fs::create_directories(empty);
  fs::create_directories(files);
  fs::copy(kScenes / "obj_mesh.json", files / "obj_mesh.json");
  fs::copy(kScenes / "models", files / "models", fs::copy_options::recursive);
  const std::string args = "render obj_mesh.json --resolution 64x48 --spp 4 --threads 1 --quiet";
  auto in = [](const fs::path& folder) {
    return "sh -c 'cd \"" + folder.string() + "\" && exec \"$0\" \"$@\"'";
  };
  CliResult r =
      runCli(args + " -o " + quoted(scratch.path / "single.png"), scratch.path, in(files));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string both = args + " -o " + quoted(scratch.path / "two.png");
  r = runCli(
      both, scratch.path,
      mpirun(1) + " " + in(files) + " '" + COVARIANT_CLI + "' " + both + " : -n 1 " + in(empty));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(test::slurp(scratch.path / "two.png"), test::slurp(scratch.path / "single.png"));
  EXPECT_TRUE(folderListing(empty).empty());
}

// --stats counts every rank: the rays of all ranks (as many as one process traces), every tile
// once, the bytes each sent.
TEST_F(Distributed, StatsCountEveryRank) {
  ScratchFolder scratch("distributed_stats");
  const fs::path scene = kScenes / "showcase.json";
  const std::string common =
      " --spp 4 --resolution 80x48 --quiet -o " + quoted(scratch.path / "image.png") + " --stats ";
  ASSERT_EQ(
      run(0, "render " + quoted(scene) + common + quoted(scratch.path / "one.json"), scratch.path)
          .code,
      0);
  const CliResult r = run(
      3, "render " + quoted(scene) + common + quoted(scratch.path / "three.json"), scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto one = nlohmann::json::parse(test::slurp(scratch.path / "one.json"));
  const auto three = nlohmann::json::parse(test::slurp(scratch.path / "three.json"));
  EXPECT_FALSE(one.contains("ranks"));
  EXPECT_EQ(three["rays_primary"], one["rays_primary"]);
  EXPECT_EQ(three["rays_shadow"], one["rays_shadow"]);
  EXPECT_EQ(three["rays_bounce"], one["rays_bounce"]);
  EXPECT_GT(one["rays_bounce"].get<long>(), 0) << "render path-traces by default";
  ASSERT_EQ(three["ranks"], 3);
  ASSERT_EQ(three["per_rank"].size(), 3u);
  int tiles = 0;
  std::uint64_t bytes = 0;
  for (const auto& rank : three["per_rank"]) {
    tiles += rank["tiles"].get<int>();
    bytes += rank["bytes_sent"].get<std::uint64_t>();
    EXPECT_GE(rank["busy_seconds"].get<double>(), 0.0);
  }
  EXPECT_EQ(tiles, 5 * 3);  // 80x48 in tiles of 16
  EXPECT_EQ(three["bytes_sent"], bytes);
  // Ranks 1 and 2 send back every pixel they rendered: 3 floats a pixel and a header a tile.
  EXPECT_GT(bytes, 0u);
  const double efficiency = three["parallel_efficiency"];
  EXPECT_GT(efficiency, 0.0);
  EXPECT_LE(efficiency, 1.0);
}

// A rank whose memory cannot hold the scene: every rank stops, its message is printed once,
// exit 3, nothing written. ASan reserves terabytes of address space at start, so a rank
// under `ulimit -v` cannot even start in the sanitizer build.
TEST_F(Distributed, RankThatCannotLoadStopsEveryRank) {
  if (kAddressSanitizer) GTEST_SKIP() << "ulimit -v and AddressSanitizer exclude each other";
  ScratchFolder scratch("distributed_load");
  const fs::path scene = scratch.write("big.json", R"({
    "camera": {"eye": [0, 1, -5], "look_at": [0, 0, 0], "resolution": [32, 32]},
    "lights": [{"type": "directional", "direction": [0, -1, 1]}],
    "meshes": {"ball": {"shape": "sphere", "segments": [2000, 1000]}},
    "instances": [{"mesh": "ball"}]
  })");
  const fs::path out = scratch.path / "out";
  fs::create_directories(out);
  const std::string args = "render " + quoted(scene) + " --quiet -o " + quoted(out / "big.png");
  const CliResult r =
      runSecondRankVia("sh -c 'ulimit -v 800000 && exec \"$0\" \"$@\"'", args, scratch.path);
  EXPECT_EQ(r.code, 3) << r.err;
  const std::size_t first = r.err.find("error: rank 1: ");
  EXPECT_NE(first, std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("error: rank 1: ", first + 1), std::string::npos) << "printed twice";
  EXPECT_TRUE(folderListing(out).empty());
}

// A rank that reports another version (the COVARIANT_TEST_REPORTED_VERSION test hook): exit 2
// naming both versions, nothing rendered.
TEST_F(Distributed, RankOfAnotherVersionIsRefused) {
  ScratchFolder scratch("distributed_version");
  const fs::path image = scratch.path / "image.png";
  const std::string args =
      "render " + quoted(kScenes / "showcase.json") + " --quiet -o " + quoted(image);
  const CliResult r =
      runSecondRankVia("env COVARIANT_TEST_REPORTED_VERSION=0.0.9", args, scratch.path);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("rank 1 runs covariant 0.0.9 but rank 0 runs covariant " COVARIANT_VERSION),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(image));
}

// The children of mpirun, rank by rank (OMPI_COMM_WORLD_RANK of their environment).
pid_t rankPid(pid_t mpirun, int rank) {
  const std::string wanted = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  const std::string parent = std::to_string(mpirun);
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string ppid = test::statusField(std::stoi(name), "PPid");
    ppid.erase(0, ppid.find_first_not_of(" \t"));
    if (ppid != parent) continue;
    const std::string environment = '\0' + test::slurp(entry.path() / "environ");
    if (environment.find('\0' + wanted + '\0') != std::string::npos) return std::stoi(name);
  }
  return -1;
}

// Waits until `rank` of the job renders: its Ctrl-C handler is in and its threads run.
pid_t waitForRendering(pid_t mpirun, int rank) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    const pid_t pid = rankPid(mpirun, rank);
    if (pid > 0 && test::catchesSigint(pid) && test::threadCount(pid) > 2) {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));  // into the tiles
      return pid;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return -1;
}

pid_t spawnMpirun(int ranks, const fs::path& scene, const fs::path& output, const fs::path& err) {
  return test::spawnProcess(
      COVARIANT_MPIEXEC,
      {COVARIANT_MPIEXEC, "--oversubscribe", "-n", std::to_string(ranks), COVARIANT_CLI, "render",
       scene.string(), "-o", output.string(), "--spp", "256", "--quiet"},
      err);
}

// SIGKILL of a rank mid-render: the job ends, non-zero, within 30 s; nothing is written.
TEST_F(Distributed, KilledRankEndsTheJob) {
  ScratchFolder scratch("distributed_kill");
  const fs::path scene = scratch.write("long.json", kLongScene), out = scratch.path / "out";
  fs::create_directories(out);
  const pid_t job = spawnMpirun(2, scene, out / "long.png", scratch.path / "stderr.txt");
  ASSERT_GT(job, 0);
  ChildGuard guard{job};
  const pid_t rank1 = waitForRendering(job, 1);
  ASSERT_GT(rank1, 0) << "rank 1 never started rendering";
  kill(rank1, SIGKILL);
  const int code = test::waitFor(job, 30);
  ASSERT_GE(code, 0) << "the job still runs 30 s after a rank was killed";
  guard.reaped = true;
  EXPECT_NE(code, 0);
  EXPECT_TRUE(folderListing(out).empty()) << "an output or a temporary file was left behind";
}

// Ctrl-C on mpirun (SIGINT; mpirun passes it on to every rank as SIGTERM): every rank stops,
// nothing is written and what an earlier run wrote is intact. The ranks exit 130; Open MPI
// 4.1's mpirun itself always reports 1 after a Ctrl-C (docs/distributed.md).
TEST_F(Distributed, CtrlCOnMpirunWritesNothing) {
  ScratchFolder scratch("distributed_interrupt");
  const fs::path scene = scratch.write("long.json", kLongScene), out = scratch.path / "out";
  fs::create_directories(out);
  const fs::path image = out / "long.png";
  std::ofstream(image, std::ios::binary) << "an earlier run's output";
  const pid_t job = spawnMpirun(2, scene, image, scratch.path / "stderr.txt");
  ASSERT_GT(job, 0);
  ChildGuard guard{job};
  ASSERT_GT(waitForRendering(job, 0), 0) << "rank 0 never started rendering";
  kill(job, SIGINT);
  const int code = test::waitFor(job, 30);
  ASSERT_GE(code, 0) << "the job still runs 30 s after Ctrl-C";
  guard.reaped = true;
  EXPECT_NE(code, 0);
  EXPECT_EQ(test::slurp(image), "an earlier run's output");
  EXPECT_EQ(folderListing(out), std::vector<std::string>{"long.png"});
}

}  // namespace
}  // namespace covariant
