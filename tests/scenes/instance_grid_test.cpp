// The benchmark grid keeps its view at every count: the same camera, the instances filling the same
// cube (so the same part of the image), smaller as there are more, each of its transform class.

#include <covariant/geometry/transform_class.h>
#include <covariant/scenes/instance_grid.h>

#include <gtest/gtest.h>

namespace covariant {
namespace {

TEST(InstanceGrid, SameFootprintAtEveryCount) {
  const Scene few = makeInstanceGrid(8, GridTransform::kAnisotropic);
  for (std::size_t count : {std::size_t{8}, std::size_t{1000}, std::size_t{100000}}) {
    const Scene grid = makeInstanceGrid(count, GridTransform::kAnisotropic);
    ASSERT_EQ(grid.instances.size(), count);
    EXPECT_EQ(grid.camera.eye, few.camera.eye) << count;
    EXPECT_EQ(grid.camera.lookAt, few.camera.lookAt) << count;
    EXPECT_EQ(grid.camera.fovYDeg, few.camera.fovYDeg) << count;
    // Around the cube, and within one cell of each face (x and y rows are always full). The
    // bounds map the object box's corners, which reach a quarter cell beyond the sphere's cell.
    const double cell = kInstanceGridExtent / std::ceil(std::cbrt(double(count)) - 1e-9);
    const double half = 0.5 * kInstanceGridExtent + 0.25 * cell;
    const Bounds3 bounds = worldBounds(grid);
    for (int axis = 0; axis < 2; ++axis) {
      EXPECT_GE(bounds.lo[axis], -half) << count;
      EXPECT_LE(bounds.hi[axis], half) << count;
      EXPECT_LE(bounds.lo[axis], -half + cell) << count;
      EXPECT_GE(bounds.hi[axis], half - cell) << count;
    }
    EXPECT_GE(bounds.lo.z, -half) << count;
    EXPECT_LE(bounds.lo.z, -half + cell) << count << ": the front face, seen by the camera";
  }
}

TEST(InstanceGrid, InstancesKeepTheirClassAsTheyShrink) {
  const Scene grid = makeInstanceGrid(1000, GridTransform::kRigid);
  for (const Instance& instance : grid.instances)
    ASSERT_EQ(classify(instance.worldFromObject.A).metric, MetricClass::kRigid);
  const Scene mirrored = makeInstanceGrid(1000, GridTransform::kMirror);
  for (const Instance& instance : mirrored.instances)
    ASSERT_TRUE(classify(instance.worldFromObject.A).mirror);
}

}  // namespace
}  // namespace covariant
