// Input files are read whole but never without bound: a regular file over the cap is refused
// before it is read, a pipe or device that does not end is cut off at the cap.

#include <covariant/util/input_file.h>

#include <covariant/util/input_error.h>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <future>
#include <string>

#include "scratch_folder.h"

namespace covariant {
namespace {

namespace fs = std::filesystem;

class InputFileTest : public ::testing::Test {
 protected:
  test::ScratchFolder scratch{"input_file"};
  const fs::path folder = scratch.path;
};

TEST_F(InputFileTest, ReadsAWholeFileUpToTheCap) {
  const std::string bytes = std::string(100'000, 'x') + "end";
  std::ofstream(folder / "a.json", std::ios::binary) << bytes;
  EXPECT_EQ(readInputFile((folder / "a.json").string(), bytes.size()), bytes);
  EXPECT_THROW(readInputFile((folder / "a.json").string(), bytes.size() - 1), ResourceError);
}

TEST_F(InputFileTest, MissingFilesAndFoldersAreInputErrors) {
  EXPECT_THROW(readInputFile((folder / "none.json").string(), 1 << 20), InputError);
  EXPECT_THROW(readInputFile(folder.string(), 1 << 20), InputError);
}

TEST_F(InputFileTest, ADeviceThatNeverEndsIsCutOffAtTheCap) {
  std::error_code ec;
  if (!fs::is_character_file(fs::status("/dev/zero", ec))) GTEST_SKIP() << "no /dev/zero";
  EXPECT_THROW(readInputFile("/dev/zero", 1 << 20), ResourceError);
  // Through a symbolic link too, with the larger cap of a regular file not applying.
  fs::create_symlink("/dev/zero", folder / "zero.obj");
  try {
    readInputFile((folder / "zero.obj").string(), std::uint64_t{1} << 40);
    ADD_FAILURE() << "read /dev/zero to the end";
  } catch (const ResourceError& e) {
    EXPECT_NE(std::string(e.what()).find("256.0 MiB"), std::string::npos) << e.what();
  }
}

TEST_F(InputFileTest, APipeIsReadToItsEnd) {
  const fs::path fifo = folder / "scene.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string bytes = std::string(300'000, 'y');  // more than a pipe's buffer
  auto writer =
      std::async(std::launch::async, [&] { std::ofstream(fifo, std::ios::binary) << bytes; });
  EXPECT_EQ(readInputFile(fifo.string(), 1 << 20), bytes);
  writer.get();
}

}  // namespace
}  // namespace covariant
