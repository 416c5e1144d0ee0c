#include "primary_rays.h"

#include "tile_loop.h"

#include <algorithm>
#include <chrono>

namespace covariant {

double traceBarePrimaryRays(const EmbreeScene& scene, const PinholeCamera& camera, int threads,
                            int tileSize, std::vector<float>& depth) {
  const int width = camera.width(), height = camera.height();
  depth.assign(static_cast<std::size_t>(width) * height, 0.f);
  const TileGrid grid{width, height, std::max(1, tileSize)};
  const auto start = std::chrono::steady_clock::now();
  forEachTile(grid, threads, [&](int index) {
    const auto [x0, y0, x1, y1] = grid.rect(index);
    for (int j = y0; j < y1; ++j)
      for (int i = x0; i < x1; ++i)
        depth[static_cast<std::size_t>(j) * width + i] =
            scene.intersectDistance(camera.generateRay(i, j, 0.5, 0.5));
    return true;
  });
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace covariant
