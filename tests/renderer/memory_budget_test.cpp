#include <covariant/renderer/memory_budget.h>

#include <covariant/renderer/renderer.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/util/format_bytes.h>
#include <covariant/util/input_error.h>

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "test_scenes.h"

namespace covariant {
namespace {

TEST(MemoryBudget, RequireMemoryThrowsResourceErrorBeyondWhatIsAvailable) {
  EXPECT_NO_THROW(requireMemory(1000, "the thing", 1000));
  try {
    requireMemory(3u << 30, "scene.json: the thing", 512u << 20);
    FAIL() << "3 GiB fit in 512 MiB";
  } catch (const ResourceError& e) {
    EXPECT_STREQ(e.what(),
                 "scene.json: the thing needs about 3.0 GiB, more than the 512.0 MiB available");
  }
}

TEST(MemoryBudget, FormatBytes) {
  EXPECT_EQ(formatBytes(512), "512 B");
  EXPECT_EQ(formatBytes(1536), "1.5 KiB");
  EXPECT_EQ(formatBytes(std::uint64_t{5} << 40), "5.0 TiB");
}

TEST(MemoryBudget, FormatCountSaysOneInTheSingular) {
  EXPECT_EQ(formatCount(1, "instance"), "1 instance");
  EXPECT_EQ(formatCount(0, "instance"), "0 instances");
  EXPECT_EQ(formatCount(219, "instance"), "219 instances");
  EXPECT_EQ(formatCount(2, "vertex", "vertices"), "2 vertices");
}

TEST(MemoryBudget, ImagesCountChannelsAndTheWriterBuffer) {
  EXPECT_EQ(estimateImageBytes(100, 50, 3, 2), 100u * 50u * 3u * 4u * 3u);
  // 16384^2 pixels with 14 channels (every AOV) for 7 variants: far more than 32 bits.
  EXPECT_EQ(estimateImageBytes(16384, 16384, 14, 7), 16384ull * 16384ull * 14ull * 4ull * 8ull);
}

TEST(MemoryBudget, FlatteningMultipliesInstancesByTriangles) {
  Scene scene = test::emptyScene();
  const auto sphere = test::addPrototype(scene, "sphere", makeSphere(64, 32));
  for (int k = 0; k < 100; ++k)
    test::addInstance(scene, sphere, translation({double(k), 0.0, 0.0}));
  const std::uint64_t instanced = estimateTracedSceneBytes(scene, false);
  const std::uint64_t flattened = estimateTracedSceneBytes(scene, true);
  for (int k = 0; k < 100; ++k)
    test::addInstance(scene, sphere, translation({double(k), 1.0, 0.0}));
  // Instanced: the mesh once, a constant per instance. Flattened: the mesh once per instance.
  const std::uint64_t perInstance = (estimateTracedSceneBytes(scene, false) - instanced) / 100;
  EXPECT_LT(perInstance, 1024u);
  EXPECT_GT(perInstance, sizeof(InstanceTransforms));
  const std::uint64_t perFlattened = (estimateTracedSceneBytes(scene, true) - flattened) / 100;
  EXPECT_GT(perFlattened, scene.prototypes[0].mesh.triangles.size() * 100);
  EXPECT_NEAR(double(estimateTracedSceneBytes(scene, true)), 2.0 * double(flattened),
              0.01 * double(flattened));
}

TEST(MemoryBudget, AvailableMemoryIsPositiveAndAtMostPhysical) {
  const std::uint64_t available = availableMemoryBytes();
  EXPECT_GT(available, 0u);
  const auto physical =
      std::uint64_t(sysconf(_SC_PHYS_PAGES)) * std::uint64_t(sysconf(_SC_PAGESIZE));
  EXPECT_LE(available, physical);
}

#if !defined(__SANITIZE_ADDRESS__)
// RLIMIT_AS (ulimit -v) caps what the process may map, whatever the machine has. In a child, so
// that the limit does not stay with the test binary; AddressSanitizer maps terabytes of shadow
// memory and cannot run under such a limit, hence not in sanitizer builds.
TEST(MemoryBudget, AddressSpaceLimitCapsTheAvailableMemory) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    long pages = 0;
    FILE* statm = std::fopen("/proc/self/statm", "r");
    if (!statm || std::fscanf(statm, "%ld", &pages) != 1) _exit(10);
    std::fclose(statm);
    const rlim_t headroom = 256u << 20;
    rlimit limit{rlim_t(pages) * rlim_t(sysconf(_SC_PAGESIZE)) + headroom, RLIM_INFINITY};
    if (setrlimit(RLIMIT_AS, &limit) != 0) _exit(11);
    const std::uint64_t available = availableMemoryBytes();
    _exit(available <= headroom && available > 0 ? 0 : 12);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "10/11: setup failed, 12: the limit was not honoured";
}
#endif

// The renderer checks before it allocates: baking 40,000 instances of a million-triangle sphere
// would take terabytes, so render() throws before flattenScene runs.
TEST(MemoryBudget, RendererRefusesAFlattenedSceneThatCannotFit) {
  Scene scene = test::emptyScene(8, 8);
  scene.path = "huge.json";
  const auto sphere = test::addPrototype(scene, "sphere", makeSphere(1024, 512));
  for (int k = 0; k < 40000; ++k)
    test::addInstance(scene, sphere, translation({double(k), 0.0, 0.0}));
  Renderer renderer(scene, RenderSettings{});
  try {
    renderer.render(*ShadingRegistry::builtIn().find("flattened"));
    FAIL() << "a flattened scene of " << scene.trianglesInstanced() << " triangles was built";
  } catch (const ResourceError& e) {
    EXPECT_NE(std::string(e.what()).find("huge.json: the flattened scene"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace covariant
