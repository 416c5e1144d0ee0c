// Ctrl-C during a long render: the command stops promptly, exits 130, leaves no temporary file
// behind, and the image an earlier render left at the output path is untouched.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.h"

extern char** environ;

namespace covariant {
namespace {

namespace fs = std::filesystem;
using testing::ScratchFolder;

// A render that takes many minutes: 4096x4096 pixels at 256 samples each.
const char* kLongScene = R"({
  "camera": {"eye": [0, 1, -5], "look_at": [0, 0, 0], "resolution": [4096, 4096]},
  "lights": [{"type": "directional", "direction": [0, -1, 1]}],
  "meshes": {"ball": {"shape": "sphere", "segments": [64, 32]}},
  "instances": [{"mesh": "ball", "transform": {"scale": [2, 1, 1]}}]
})";

// A field of /proc/PID/status, e.g. "SigCgt" (caught signals, hex mask).
std::string statusField(pid_t pid, const std::string& key) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + ":", 0) == 0) return line.substr(key.size() + 1);
  return {};
}

bool catchesSigint(pid_t pid) {
  const std::string mask = statusField(pid, "SigCgt");
  return !mask.empty() && (std::stoull(mask, nullptr, 16) >> (SIGINT - 1) & 1u) != 0;
}

int threadCount(pid_t pid) {
  const std::string threads = statusField(pid, "Threads");
  return threads.empty() ? 0 : std::stoi(threads);
}

// Polls for the child's exit for up to `seconds`; -1 if it is still running.
int waitFor(pid_t pid, int seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid)
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return -1;
}

// Kills and reaps the child unless it was reaped: a failed assertion must not leave a render
// running.
struct ChildGuard {
  pid_t pid;
  bool reaped = false;
  ~ChildGuard() {
    if (reaped) return;
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
};

TEST(Interrupt, SigintStopsTheRenderWithoutWritingAnything) {
  ScratchFolder scratch("interrupt");
  const fs::path scene = scratch.write("long.json", kLongScene);
  const fs::path out = scratch.path / "out";
  fs::create_directories(out);
  const fs::path image = out / "long.png", err = scratch.path / "stderr.txt";
  const std::string earlier = "an earlier render";
  std::ofstream(image, std::ios::binary) << earlier;

  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&files, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  std::vector<std::string> args = {COVARIANT_CLI,  "render", scene.string(), "-o",
                                   image.string(), "--spp",  "256"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t child = 0;
  ASSERT_EQ(posix_spawn(&child, COVARIANT_CLI, &files, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&files);
  ChildGuard guard{child};

  // Interrupt once the handler is installed and worker threads run (building or rendering);
  // before the handler, SIGINT would simply kill the process, which proves nothing.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!(catchesSigint(child) && threadCount(child) > 1) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(catchesSigint(child)) << "the command installs no SIGINT handler";
  kill(child, SIGINT);

  // The full render takes many minutes; a working interrupt ends it within a row of pixels.
  const int code = waitFor(child, 120);
  ASSERT_GE(code, 0) << "still rendering two minutes after SIGINT";
  guard.reaped = true;
  const std::string message = testing::slurp(err);
  EXPECT_EQ(code, 130) << message;
  EXPECT_NE(message.find("interrupted: nothing was written"), std::string::npos) << message;
  EXPECT_EQ(testing::slurp(image), earlier);
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(out))
    left.push_back(entry.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"long.png"}) << "a temporary file was left behind";
}

}  // namespace
}  // namespace covariant
