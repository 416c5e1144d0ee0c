#include <covariant/renderer/image_output.h>
#include <covariant/renderer/output_file.h>
#include <covariant/scenes/input_error.h>

#include <gtest/gtest.h>
#include <filesystem>
#include <fstream>

#include "scratch_folder.h"

namespace covariant {
namespace {

namespace fs = std::filesystem;

class ImageOutputTest : public ::testing::Test {
 protected:
  testing::ScratchFolder scratch{"image_output"};
  const fs::path folder = scratch.path;
  std::string bytesOf(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  std::size_t entries() {
    return std::distance(fs::directory_iterator(folder), fs::directory_iterator());
  }
};

Image gradient(int w, int h, std::vector<std::string> channels) {
  Image image(w, h, std::move(channels));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (std::size_t c = 0; c < image.channelCount(); ++c)
        image.at(x, y)[c] = float(x + y + c) / float(w + h);
  return image;
}

TEST_F(ImageOutputTest, ExrKeepsFloatChannelsAndNames) {
  const Image image = gradient(8, 4, {"R", "G", "B", "N.X", "N.Y", "N.Z", "instance"});
  const std::string path = (folder / "a.exr").string();
  writeImage(image, path);
  const Image back = readImage(path);
  ASSERT_EQ(back.width, 8);
  ASSERT_EQ(back.channelCount(), 7u);
  for (const std::string& name : image.channels) {
    const int c = back.channelIndex(name);
    ASSERT_GE(c, 0) << name;
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 8; ++x)
        EXPECT_EQ(back.at(x, y)[c], image.at(x, y)[image.channelIndex(name)]);
  }
  EXPECT_EQ(entries(), 1u) << "no temporary left behind";
}

TEST_F(ImageOutputTest, PngIsSrgbEncoded) {
  Image image(2, 1, {"R", "G", "B"});
  image.at(0, 0)[0] = 0.5f;  // sRGB(0.5) = 0.7354
  image.at(1, 0)[1] = 2.0f;  // clamped
  const std::string path = (folder / "a.png").string();
  writeImage(image, path);
  const Image back = readImage(path);
  EXPECT_NEAR(back.at(0, 0)[0], 0.7354f, 1.f / 255.f);
  EXPECT_EQ(back.at(1, 0)[1], 1.f);
}

TEST_F(ImageOutputTest, BadTargetsAreInputErrorsAndTouchNothing) {
  const fs::path existing = folder / "keep.png";
  { std::ofstream(existing) << "precious"; }
  EXPECT_THROW(checkOutputPath((folder / "missing" / "x.png").string()), InputError);
  EXPECT_THROW(checkOutputPath((folder / "x.unknownformat").string()), InputError);
  EXPECT_THROW(checkOutputPath((folder / "noextension").string()), InputError);
  EXPECT_THROW(checkOutputPath(folder.string() + "/"), InputError);
  EXPECT_THROW(checkOutputPath((folder / "x.png").string(), true), InputError) << "AOVs need EXR";
  EXPECT_THROW(writeImage(gradient(2, 2, {"R", "G", "B"}), (existing / "x.png").string()),
               InputError);
  EXPECT_EQ(bytesOf(existing), "precious");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(ImageOutputTest, AtomicTextWrite) {
  const fs::path target = folder / "stats.json";
  writeFileAtomically(target.string(), "{}\n");
  EXPECT_EQ(bytesOf(target), "{}\n");
  writeFileAtomically(target.string(), "{\"a\":1}\n");
  EXPECT_EQ(bytesOf(target), "{\"a\":1}\n");
  EXPECT_EQ(entries(), 1u);
}

}  // namespace
}  // namespace covariant
