#include <covariant/renderer/camera.h>
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/sample_offset.h>

#include <gtest/gtest.h>
#include <cmath>

namespace covariant {
namespace {

TEST(PinholeCamera, MatchesTheSpecFormula) {
  Camera c;
  c.eye = {1.0, 2.0, -3.0};
  c.lookAt = {0.5, 0.0, 1.0};
  c.up = {0.0, 1.0, 0.0};
  c.fovYDeg = 50.0;
  const int W = 64, H = 48;
  PinholeCamera camera(c, W, H);
  const glm::dvec3 f = glm::normalize(c.lookAt - c.eye);
  const glm::dvec3 r = glm::normalize(glm::cross(f, c.up));
  const glm::dvec3 u = glm::cross(r, f);
  const double t = std::tan(50.0 * M_PI / 360.0);
  for (int j : {0, 7, 47})
    for (int i : {0, 31, 63}) {
      const double sx = 0.25, sy = 0.75;
      const glm::dvec3 expected = glm::normalize(
          f + (2 * (i + sx) / W - 1) * t * (double(W) / H) * r + (1 - 2 * (j + sy) / H) * t * u);
      const glm::dvec3 d = camera.directionThrough(i, j, sx, sy);
      EXPECT_NEAR(glm::length(d - expected), 0.0, 1e-14) << i << "," << j;
    }
  // Pixel (0, 0) looks up and to the left: against r, along u.
  const glm::dvec3 corner = camera.directionThrough(0, 0, 0.5, 0.5);
  EXPECT_LT(glm::dot(corner, r), 0.0);
  EXPECT_GT(glm::dot(corner, u), 0.0);
}

TEST(PinholeCamera, ClipSpaceKeepsPixelCentresOnTheirRays) {
  Camera c;
  c.eye = {0.0, 1.0, -5.0};
  c.lookAt = {0.0, 0.0, 0.0};
  PinholeCamera camera(c, 80, 60);
  const glm::dmat4 Q = camera.clipFromView() * camera.viewFromWorld();
  const glm::dvec3 p = c.eye + 4.0 * camera.directionThrough(10, 50, 0.5, 0.5);
  const glm::dvec4 clip = Q * glm::dvec4(p, 1.0);
  const double ndcX = clip.x / clip.w, ndcY = clip.y / clip.w;
  EXPECT_NEAR((ndcX + 1) / 2 * 80, 10.5, 1e-9);
  EXPECT_NEAR((1 - ndcY) / 2 * 60, 50.5, 1e-9);
}

TEST(SampleOffset, CentreAtOneSampleAndStratifiedOtherwise) {
  EXPECT_EQ(sampleOffset(7, 3, 4, 10, 0, 1), glm::dvec2(0.5, 0.5));
  // 4 samples: one per quadrant.
  bool quadrant[2][2] = {};
  for (int s = 0; s < 4; ++s) {
    const glm::dvec2 o = sampleOffset(7, 3, 4, 10, s, 4);
    ASSERT_GE(o.x, 0.0);
    ASSERT_LT(o.x, 1.0);
    ASSERT_GE(o.y, 0.0);
    ASSERT_LT(o.y, 1.0);
    quadrant[o.x >= 0.5][o.y >= 0.5] = true;
  }
  EXPECT_TRUE(quadrant[0][0] && quadrant[0][1] && quadrant[1][0] && quadrant[1][1]);
  EXPECT_EQ(sampleOffset(7, 3, 4, 10, 2, 4), sampleOffset(7, 3, 4, 10, 2, 4));
  EXPECT_NE(sampleOffset(7, 3, 4, 10, 2, 4), sampleOffset(8, 3, 4, 10, 2, 4));
}

}  // namespace
}  // namespace covariant
