// Ctrl-C during a long render or validate: the command stops promptly, exits 130, leaves no
// temporary file behind, and what an earlier run left at the output paths is untouched. The
// commands that do not poll (bench here) are ended by SIGINT at once, writing nothing.

#include <gtest/gtest.h>
#include <fstream>
#include <string>
#include <vector>

#include "child_process.h"
#include "cli_runner.h"

namespace covariant {
namespace {

namespace fs = std::filesystem;
using test::catchesSigint;
using test::ChildGuard;
using test::folderListing;
using test::ScratchFolder;
using test::threadCount;
using test::waitFor;

// A render that takes many minutes: 4096x4096 pixels at 256 samples each.
const char* kLongScene = R"({
  "camera": {"eye": [0, 1, -5], "look_at": [0, 0, 0], "resolution": [4096, 4096]},
  "lights": [{"type": "directional", "direction": [0, -1, 1]}],
  "meshes": {"ball": {"shape": "sphere", "segments": [64, 32]}},
  "instances": [{"mesh": "ball", "transform": {"scale": [2, 1, 1]}}]
})";

// Starts the command with stdin and stdout on /dev/null and stderr into `err`.
pid_t spawnCli(std::vector<std::string> args, const fs::path& err) {
  args.insert(args.begin(), COVARIANT_CLI);
  return test::spawnProcess(COVARIANT_CLI, std::move(args), err);
}

// Waits until worker threads run (building or rendering), at most two minutes.
void waitForWorkers(pid_t child, bool handler) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!((!handler || catchesSigint(child)) && threadCount(child) > 1) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

// Runs a polling command (`args`, on the long scene) whose one output, `output`, already holds
// an earlier run's bytes; interrupts it once its handler is installed and worker
// threads run (before the handler, SIGINT would simply kill the process, which proves nothing);
// and requires exit 130, the message, the earlier bytes intact and nothing else in `out`.
void expectInterruptWritesNothing(const ScratchFolder& scratch, std::vector<std::string> args,
                                  const fs::path& out, const fs::path& output) {
  const fs::path err = scratch.path / "stderr.txt";
  const std::string earlier = "an earlier run's output";
  std::ofstream(output, std::ios::binary) << earlier;

  const pid_t child = spawnCli(std::move(args), err);
  ASSERT_GT(child, 0);
  ChildGuard guard{child};
  waitForWorkers(child, true);
  ASSERT_TRUE(catchesSigint(child)) << "the command installs no SIGINT handler";
  kill(child, SIGINT);

  // The full run takes many minutes; a working interrupt ends it within a row of pixels.
  const int code = waitFor(child, 120);
  ASSERT_GE(code, 0) << "still running two minutes after SIGINT";
  guard.reaped = true;
  const std::string message = test::slurp(err);
  EXPECT_EQ(code, 130) << message;
  EXPECT_NE(message.find("interrupted: nothing was written"), std::string::npos) << message;
  EXPECT_EQ(test::slurp(output), earlier);
  EXPECT_EQ(folderListing(out), std::vector<std::string>{output.filename().string()})
      << "another output or a temporary file was left behind";
}

TEST(Interrupt, SigintStopsTheRenderWithoutWritingAnything) {
  ScratchFolder scratch("interrupt");
  const fs::path scene = scratch.write("long.json", kLongScene), out = scratch.path / "out";
  fs::create_directories(out);
  const fs::path image = out / "long.png";
  expectInterruptWritesNothing(
      scratch, {"render", scene.string(), "-o", image.string(), "--spp", "256"}, out, image);
}

// validate renders nine images of the same rays: Ctrl-C must stop it too, before the report and
// the image folder are written. 1024x1024 keeps its nine images small (the full run would take
// many minutes all the same).
TEST(Interrupt, SigintStopsValidateWithoutWritingAnything) {
  ScratchFolder scratch("interrupt_validate");
  const fs::path scene = scratch.write("long.json", kLongScene), out = scratch.path / "out";
  fs::create_directories(out);
  const fs::path report = out / "report.json";
  expectInterruptWritesNothing(
      scratch,
      {"validate", scene.string(), "--json", report.string(), "--out-dir",
       (out / "images").string(), "--resolution", "1024x1024", "--spp", "1024"},
      out, report);
}

// bench does not poll; SIGINT keeps its default action and ends it at once, with no report.
TEST(Interrupt, SigintEndsBenchAtOnce) {
  ScratchFolder scratch("interrupt_bench");
  const fs::path out = scratch.path / "out";
  fs::create_directories(out);
  const fs::path err = scratch.path / "stderr.txt";
  const pid_t child = spawnCli({"bench", "--json", (out / "bench.json").string()}, err);
  ASSERT_GT(child, 0);
  ChildGuard guard{child};
  waitForWorkers(child, false);
  EXPECT_FALSE(catchesSigint(child)) << "bench catches SIGINT but does not poll for it";
  kill(child, SIGINT);

  const int code = waitFor(child, 30);
  ASSERT_GE(code, 0) << "bench still running 30 s after SIGINT";
  guard.reaped = true;
  EXPECT_EQ(code, 128 + SIGINT) << test::slurp(err);
  EXPECT_TRUE(folderListing(out).empty()) << "bench left a file behind";
}

}  // namespace
}  // namespace covariant
