// Output targets that are not plain files: symbolic links are written through (the link stays),
// devices and pipes are never renamed over (text goes straight into them, images refuse them).

#include <covariant/util/output_file.h>

#include <covariant/renderer/image_output.h>
#include <covariant/util/input_error.h>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <future>
#include <stdexcept>
#include <string>
#include <vector>

#include "scratch_folder.h"

namespace covariant {
namespace {

namespace fs = std::filesystem;

class OutputFileTest : public ::testing::Test {
 protected:
  test::ScratchFolder scratch{"output_file"};
  const fs::path folder = scratch.path;
  std::size_t entries() const {
    return static_cast<std::size_t>(
        std::distance(fs::directory_iterator(folder), fs::directory_iterator()));
  }
};

bool isCharacterDevice(const fs::path& path) {
  std::error_code ec;
  return fs::is_character_file(fs::symlink_status(path, ec));
}

// A private copy of a memory device (1,3 is null, 1,7 is full) in the scratch folder, so that a
// regression replaces that node and not the machine's /dev/null. False where nodes cannot be
// made or used (not root, or a nodev mount).
bool makeDevice(const fs::path& path, unsigned minor) {
  if (::mknod(path.c_str(), S_IFCHR | 0666, makedev(1, minor)) != 0) return false;
  const int fd = ::open(path.c_str(), O_WRONLY);
  if (fd < 0) return false;
  ::close(fd);
  return true;
}

TEST_F(OutputFileTest, WritesThroughASymbolicLinkAndKeepsTheLink) {
  fs::create_directories(folder / "real");
  std::ofstream(folder / "real" / "report.json") << "old";
  fs::create_symlink("real/report.json", folder / "link.json");
  fs::create_symlink("link.json", folder / "chain.json");  // a link to a link

  writeFileAtomically((folder / "chain.json").string(), "new");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(folder / "chain.json")));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(folder / "link.json")));
  EXPECT_EQ(test::slurp(folder / "real" / "report.json"), "new");
  EXPECT_EQ(entries(), 3u) << "a temporary file was left behind";
}

TEST_F(OutputFileTest, WritesAnImageThroughADanglingLinkIntoItsFolder) {
  fs::create_directories(folder / "images");
  fs::create_symlink("images/out.png", folder / "out.png");  // the target does not exist yet
  Image image(4, 2, {"R", "G", "B"});
  writeImage(image, (folder / "out.png").string());
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(folder / "out.png")));
  EXPECT_TRUE(fs::is_regular_file(folder / "images" / "out.png"));
  EXPECT_EQ(readImage((folder / "out.png").string()).width, 4);
}

TEST_F(OutputFileTest, ASymbolicLinkLoopIsAnInputError) {
  fs::create_symlink("b.json", folder / "a.json");
  fs::create_symlink("a.json", folder / "b.json");
  EXPECT_THROW(checkWritableTarget((folder / "a.json").string(), true), InputError);
  EXPECT_THROW(writeFileAtomically((folder / "a.json").string(), "x"), InputError);
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(folder / "a.json")));
}

TEST_F(OutputFileTest, TextGoesStraightIntoACharacterDevice) {
  const fs::path null = folder / "null", full = folder / "full";
  if (!makeDevice(null, 3) || !makeDevice(full, 7))
    GTEST_SKIP() << "cannot make device nodes here (needs root and a mount without nodev)";
  writeFileAtomically(null.string(), "discarded");
  EXPECT_TRUE(isCharacterDevice(null));
  // A full device refuses every write: the failure is reported, and the device is still one.
  EXPECT_THROW(writeFileAtomically(full.string(), std::string(1 << 16, 'x')), std::runtime_error);
  EXPECT_TRUE(isCharacterDevice(full));
  EXPECT_EQ(entries(), 2u) << "a temporary file was left behind";
}

TEST_F(OutputFileTest, TextGoesStraightIntoAPipe) {
  const fs::path fifo = folder / "pipe.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto reader = std::async(std::launch::async, [&] { return test::slurp(fifo); });
  writeFileAtomically(fifo.string(), "{\"ok\": true}\n");
  EXPECT_EQ(reader.get(), "{\"ok\": true}\n");
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(fifo)));
  EXPECT_EQ(entries(), 1u);
}

TEST_F(OutputFileTest, ImagesRefuseDevicesPipesAndLinksToThem) {
  ASSERT_EQ(::mkfifo((folder / "pipe.png").c_str(), 0600), 0);
  std::vector<fs::path> targets = {folder / "pipe.png"};
  if (makeDevice(folder / "null", 3)) {
    fs::create_symlink("null", folder / "null.png");
    targets.push_back(folder / "null");
    targets.push_back(folder / "null.png");
  }
  for (const fs::path& target : targets) {
    SCOPED_TRACE(target.string());
    EXPECT_THROW(checkWritableTarget(target.string()), InputError);
    EXPECT_THROW(writeImage(Image(2, 2, {"R", "G", "B"}), target.string()), InputError);
  }
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(folder / "pipe.png")));
  if (targets.size() > 1) {
    EXPECT_TRUE(isCharacterDevice(folder / "null"));
    EXPECT_TRUE(fs::is_symlink(fs::symlink_status(folder / "null.png")));
  }
  EXPECT_EQ(entries(), targets.size());
}

}  // namespace
}  // namespace covariant
