// Smaller copies for pictures shown smaller than rendered: block means, partial blocks at the
// right and bottom edges included.

#include <covariant/renderer/image_reduce.h>

#include <gtest/gtest.h>

namespace covariant {
namespace {

// A 5 x 3 one-channel image whose value at (x, y) is x + 10 y.
Image ramp() {
  Image image(5, 3, {"Y"});
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) *image.at(x, y) = float(x + 10 * y);
  return image;
}

TEST(ImageReduce, BoxMeansEachBlockAndTheEdgeBlocksOverWhatTheyHold) {
  const Image reduced = boxReduced(ramp(), 2);
  ASSERT_EQ(reduced.width, 3);
  ASSERT_EQ(reduced.height, 2);
  EXPECT_FLOAT_EQ(*reduced.at(0, 0), (0 + 1 + 10 + 11) / 4.f);
  EXPECT_FLOAT_EQ(*reduced.at(2, 0), (4 + 14) / 2.f);   // the right edge: one column
  EXPECT_FLOAT_EQ(*reduced.at(1, 1), (22 + 23) / 2.f);  // the bottom edge: one row
  EXPECT_FLOAT_EQ(*reduced.at(2, 1), 24.f);             // the corner: one pixel
}

TEST(ImageReduce, FactorOneIsTheImageAndBelowOneIsRefused) {
  const Image image = ramp();
  EXPECT_EQ(boxReduced(image, 1).pixels, image.pixels);
  EXPECT_THROW(boxReduced(image, 0), std::invalid_argument);
}

}  // namespace
}  // namespace covariant
