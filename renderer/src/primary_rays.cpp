#include <covariant/renderer/primary_rays.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <algorithm>
#include <chrono>

namespace covariant {

double traceBarePrimaryRays(const EmbreeScene& scene, const PinholeCamera& camera, int threads,
                            int tileSize, std::vector<float>& depth) {
  const int width = camera.width(), height = camera.height();
  depth.assign(static_cast<std::size_t>(width) * height, 0.f);
  const int tile = std::max(1, tileSize);
  const int tilesX = (width + tile - 1) / tile, tilesY = (height + tile - 1) / tile;
  const auto start = std::chrono::steady_clock::now();
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<int>(0, tilesX * tilesY, 1), [&](const tbb::blocked_range<int>& r) {
          for (int index = r.begin(); index != r.end(); ++index) {
            const int x0 = (index % tilesX) * tile, y0 = (index / tilesX) * tile;
            const int x1 = std::min(x0 + tile, width), y1 = std::min(y0 + tile, height);
            for (int j = y0; j < y1; ++j)
              for (int i = x0; i < x1; ++i)
                depth[static_cast<std::size_t>(j) * width + i] =
                    scene.intersectDistance(camera.generateRay(i, j, 0.5, 0.5));
          }
        });
  });
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace covariant
