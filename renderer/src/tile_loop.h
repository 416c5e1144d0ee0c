#pragma once

// The one parallel loop over an image's tiles, and the arena that sets a render's thread count.

#include <covariant/renderer/tile_schedule.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace covariant {

// `threads` threads; 0: every core.
inline tbb::task_arena arenaOf(int threads) {
  return tbb::task_arena(threads > 0 ? threads : tbb::task_arena::automatic);
}

// Calls `renderTile(index)` for every tile of `grid` on `threads` threads, one tile per task so
// that slow tiles spread out. A call that returns false (cancelled) ends its task early.
template <typename RenderTile>
void forEachTile(const TileGrid& grid, int threads, RenderTile&& renderTile) {
  tbb::task_arena arena = arenaOf(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, grid.count(), 1),
                      [&](const tbb::blocked_range<int>& range) {
                        for (int index = range.begin(); index != range.end(); ++index)
                          if (!renderTile(index)) return;
                      });
  });
}

}  // namespace covariant
