// PNG textures are checked before libpng decodes them: an interlaced image decodes to its
// pixels, and damage inside a complete file (chunks reaching IEND) is one InputError at the
// material's key with nothing on stderr, where libpng's error path printed lines of its own.

#include <covariant/scenes/scene_loader.h>
#include <covariant/util/input_error.h>

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "scratch_folder.h"

namespace covariant {
namespace {

std::string bigEndian(std::uint32_t value) {
  return {char(value >> 24), char(value >> 16), char(value >> 8), char(value)};
}

std::string chunk(const std::string& type, const std::string& body) {
  const std::string typed = type + body;
  const auto crc = crc32(0L, reinterpret_cast<const Bytef*>(typed.data()), uInt(typed.size()));
  return bigEndian(std::uint32_t(body.size())) + typed + bigEndian(std::uint32_t(crc));
}

std::string deflated(const std::string& raw) {
  uLongf size = compressBound(uLong(raw.size()));
  std::string out(size, '\0');
  compress(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
           uLong(raw.size()));
  out.resize(size);
  return out;
}

// An 8-bit RGB PNG of `width` x `height` whose pixel (x, y) is white where (x + y) is even,
// black elsewhere; Adam7-interlaced or not; `idat` replaces the deflated image data.
std::string png(int width, int height, bool interlaced, const std::string* idat = nullptr) {
  static const int kAdam7[7][4] = {{0, 0, 8, 8}, {4, 0, 8, 8}, {0, 4, 4, 8}, {2, 0, 4, 4},
                                   {0, 2, 2, 4}, {1, 0, 2, 2}, {0, 1, 1, 2}};
  static const int kWhole[1][4] = {{0, 0, 1, 1}};
  std::string raw;
  for (const auto& a : interlaced ? std::vector<const int*>(std::begin(kAdam7), std::end(kAdam7))
                                  : std::vector<const int*>{kWhole[0]})
    for (int y = a[1]; y < height; y += a[3]) {
      if (a[0] >= width) break;
      raw += '\0';  // filter type None
      for (int x = a[0]; x < width; x += a[2]) raw += std::string(3, (x + y) % 2 ? '\0' : '\xff');
    }
  const std::string header = bigEndian(std::uint32_t(width)) + bigEndian(std::uint32_t(height)) +
                             std::string{8, 2, 0, 0, char(interlaced)};
  return "\x89PNG\r\n\x1a\n" + chunk("IHDR", header) + chunk("IDAT", idat ? *idat : deflated(raw)) +
         chunk("IEND", "");
}

std::string sceneFor(const std::string& image) {
  return R"({"camera": {"eye": [0, 2, -3], "look_at": [0, 0, 0]},
            "materials": {"m": {"albedo_texture": ")" +
         image + R"("}}, "meshes": {"floor": {"shape": "plane"}},
            "instances": [{"mesh": "floor", "material": "m"}]})";
}

TEST(PngCheck, InterlacedAndPlainImagesDecodeToTheirPixels) {
  test::ScratchFolder dir("png_interlaced");
  for (const bool interlaced : {false, true}) {
    for (const auto& [w, h] : {std::pair{5, 3}, std::pair{1, 1}, std::pair{9, 10}}) {
      SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + (interlaced ? " interlaced" : ""));
      dir.write("image.png", png(w, h, interlaced));
      const Scene scene = loadScene(dir.write("scene.json", sceneFor("image.png")).string());
      const auto& texture = scene.materials.at(0).albedoTexture.texture;
      ASSERT_TRUE(texture);
      ASSERT_EQ(texture->width, w);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          ASSERT_EQ(texture->at(x, y), glm::vec3((x + y) % 2 ? 0.f : 1.f)) << x << ", " << y;
    }
  }
}

TEST(PngCheck, DamageInsideACompleteFileIsOneCleanError) {
  test::ScratchFolder dir("png_damage");
  const std::string notDeflate = "\x78\x9c\xff\xff\xff\xff\xff\xff";
  std::string rows;  // 2x2: two rows of a filter byte and two pixels; the second filter is 7
  rows += '\0' + std::string(6, '\x10') + '\x07' + std::string(6, '\x10');
  const std::string badFilter = deflated(rows), short_ = deflated(std::string(5, '\0'));
  std::string badCrc = png(2, 2, false);
  badCrc[badCrc.size() - 12 - 1] ^= 1;  // the last byte of the IDAT chunk's CRC
  const std::pair<std::string, std::string> cases[] = {
      {png(2, 2, false, &notDeflate), "its image data is corrupt (invalid block type)"},
      {png(2, 2, false, &badFilter), "its image data has a row of unknown filter type 7"},
      {png(2, 2, false, &short_), "its image data ends after 5 of the 14 bytes its header needs"},
      {badCrc, "its IDAT chunk at byte 33 fails its CRC check"},
  };
  for (const auto& [bytes, why] : cases) {
    SCOPED_TRACE(why);
    dir.write("image.png", bytes);
    const std::string path = dir.write("scene.json", sceneFor("image.png")).string();
    ::testing::internal::CaptureStderr();
    try {
      loadScene(path);
      ADD_FAILURE() << "loaded";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("/materials/m/albedo_texture: "), std::string::npos) << what;
      EXPECT_NE(what.find(": the PNG is damaged: " + why), std::string::npos) << what;
    }
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  }
}

}  // namespace
}  // namespace covariant
