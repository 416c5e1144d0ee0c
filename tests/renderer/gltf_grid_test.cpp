// The glTF file of the anisotropic grid that bench hands to Blender (the `cycles` section): loaded
// back, it is the grid itself. Its two nodes per instance compose R S Q^T exactly, shear included;
// the camera looks where the grid's does, the light is the grid's key light, and the ground lies
// under the grid.

#include <gtest/gtest.h>

#include <covariant/bench/gltf_grid.h>
#include <covariant/scenes/instance_grid.h>
#include <covariant/scenes/scene_file.h>

#include "../scratch_folder.h"

namespace covariant {
namespace {

TEST(GltfGrid, LoadsBackAsTheGrid) {
  test::ScratchFolder scratch("gltf_grid");
  const std::size_t count = 125;
  const auto file = scratch.path / "grid.gltf";
  writeAnisotropicGridGltf(count, 64, 48, file);
  ASSERT_TRUE(std::filesystem::exists(scratch.path / "grid.bin"));
  const Scene grid = makeInstanceGrid(count, GridTransform::kAnisotropic, 1, 24, 64, 48);
  const Scene loaded = loadAnyScene(file.string());

  ASSERT_EQ(loaded.instances.size(), count + 1) << "the ground, then the grid";
  double worst = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    const Affine& a = grid.instances[k].worldFromObject;
    const Affine& b = loaded.instances[k + 1].worldFromObject;
    for (int c = 0; c < 3; ++c) {
      worst = std::max(worst, glm::length(a.A[c] - b.A[c]));
      EXPECT_NEAR(glm::length(a.t - b.t), 0.0, 1e-5 * kInstanceGridExtent) << k;
    }
  }
  EXPECT_LT(worst, 1e-6) << "the linear parts, as floats in the file";
  ASSERT_EQ(loaded.prototypes.size(), 2u);
  const Instance& ground = loaded.instances[0];
  const Instance& sphere = loaded.instances[1];
  EXPECT_EQ(loaded.prototypes[sphere.prototype].mesh.triangleCount(),
            grid.prototypes[0].mesh.triangleCount());
  EXPECT_EQ(loaded.prototypes[ground.prototype].mesh.triangleCount(), 2u);
  // Below every sphere (each within its cell, of radius at most 1/2.5 of one), and wider.
  double lowest = 1e30;
  for (const Instance& i : grid.instances) lowest = std::min(lowest, i.worldFromObject.t.y);
  const double cell = kInstanceGridExtent / 5.0;
  EXPECT_LT(ground.worldFromObject.t.y, lowest - cell / 2.5);
  for (const glm::vec3& p : loaded.prototypes[ground.prototype].mesh.positions) {
    const glm::dvec3 world = ground.worldFromObject.applyPoint(glm::dvec3(p));
    EXPECT_NEAR(std::abs(world.x), 2.0 * kInstanceGridExtent, 1e-3);
    EXPECT_NEAR(std::abs(world.z), 2.0 * kInstanceGridExtent, 1e-3);
  }
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(loaded.materials[ground.material].albedo[c], kGridGroundAlbedo, 1e-7);

  const glm::dvec3 want = glm::normalize(grid.camera.lookAt - grid.camera.eye);
  const glm::dvec3 got = glm::normalize(loaded.camera.lookAt - loaded.camera.eye);
  EXPECT_NEAR(glm::length(loaded.camera.eye - grid.camera.eye), 0.0, 1e-9);
  EXPECT_NEAR(glm::dot(want, got), 1.0, 1e-12);
  EXPECT_NEAR(glm::dot(glm::cross(got, loaded.camera.up), want), 0.0, 1e-9) << "no roll";
  EXPECT_NEAR(glm::dot(loaded.camera.up, grid.camera.up), 1.0, 1e-1) << "upright";
  EXPECT_DOUBLE_EQ(loaded.camera.fovYDeg, grid.camera.fovYDeg);

  ASSERT_EQ(loaded.lights.size(), 1u) << "the key light; the ambient one has no glTF form";
  const Light& key = grid.lights.front();
  EXPECT_EQ(loaded.lights[0].type, LightType::kDirectional);
  EXPECT_NEAR(glm::dot(glm::normalize(loaded.lights[0].direction), glm::normalize(key.direction)),
              1.0, 1e-12);
  EXPECT_NEAR(loaded.lights[0].intensity, key.intensity, 1e-12);
}

}  // namespace
}  // namespace covariant
