// validate's HTML report reduces large renders for the page: a heat map keeps a single differing
// pixel, a tie shows in its block, and a difference outside ties shows rather than a tie.

#include <covariant/report/report_images.h>

#include <covariant/renderer/image_output.h>
#include <covariant/renderer/image_reduce.h>

#include <gtest/gtest.h>

namespace covariant {
namespace {

constexpr int kWidth = 1440, kHeight = 1080;  // reduced by 2 for the page (at most 720 a side)

Image grey(float value) {
  Image image(kWidth, kHeight, {"R", "G", "B"});
  std::fill(image.pixels.begin(), image.pixels.end(), value);
  return image;
}

bool isTieColour(const float* rgb) {
  for (int c = 0; c < 3; ++c)
    if (std::abs(rgb[c] - kTieColour[c] / 255.f) > 1e-6f) return false;
  return true;
}

bool isGrey(const float* rgb) {
  return rgb[0] == rgb[1] && rgb[1] == rgb[2];
}

struct ReducedHeatMap : ::testing::Test {
  const Image reference = grey(0.5f);
  Image variant = grey(0.5f);
  std::vector<std::uint8_t> ties = std::vector<std::uint8_t>(std::size_t(kWidth) * kHeight, 0);
  Image heatMap() {
    return heatMapOverReference(dimmedBackdrop(displayImage(boxReduced(reference, 2))), reference,
                                variant, 1e-3, ties, 2);
  }
  void differAt(int x, int y) { variant.at(x, y)[1] = 0.9f; }
  void tieAt(int x, int y) { ties[std::size_t(y) * kWidth + x] = 1; }
};

TEST_F(ReducedHeatMap, OneDifferingPixelColoursItsBlock) {
  differAt(1001, 333);
  const Image heat = heatMap();
  ASSERT_EQ(heat.width, kWidth / 2);
  ASSERT_EQ(heat.height, kHeight / 2);
  EXPECT_FALSE(isGrey(heat.at(500, 166)));
  EXPECT_TRUE(isGrey(heat.at(501, 166)));
  EXPECT_TRUE(isGrey(heat.at(0, 0)));
}

TEST_F(ReducedHeatMap, ATieShowsInItsBlockAndADifferenceOutsideTiesWinsOverIt) {
  tieAt(10, 10);
  differAt(10, 10);  // excused: on the tie
  tieAt(20, 20);
  differAt(21, 21);  // not excused, in the same block as the tie at (20, 20)
  const Image heat = heatMap();
  EXPECT_TRUE(isTieColour(heat.at(5, 5)));
  EXPECT_FALSE(isTieColour(heat.at(10, 10)));
  EXPECT_FALSE(isGrey(heat.at(10, 10)));
}

TEST(ReportImages, PicturesOfALargeRenderAreReducedToThePageSize) {
  ValidationReport report;
  report.reference = "world";
  report.tolerance = 1e-3;
  report.imageNames = {"world", "naive"};
  report.images = {grey(0.5f), grey(0.5f)};
  VariantComparison naive;
  naive.name = "naive";
  report.variants = {naive};
  const ReportImages images = encodeReportImages(report);
  EXPECT_EQ(images.width, kWidth / 2);
  EXPECT_EQ(images.height, kHeight / 2);
  EXPECT_EQ(images.variants.size(), 1u);
  EXPECT_EQ(images.heatMaps.size(), 1u);
}

}  // namespace
}  // namespace covariant
