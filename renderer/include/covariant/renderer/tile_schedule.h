#pragma once

// Which tiles of an image this process renders. Without a schedule the renderer renders every
// tile itself; a distributed run (docs/distributed.md) hands tiles out from rank 0 and sends
// each finished tile back to it.

#include <covariant/renderer/hit_records.h>
#include <covariant/renderer/image.h>

#include <functional>
#include <vector>

namespace covariant {

// The tiles of an image, numbered row by row from the top left; the last row and column may be
// narrower.
struct TileGrid {
  int width = 0, height = 0, tile = 16;

  struct Rect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) x [y0, y1)
  };
  int columns() const { return (width + tile - 1) / tile; }
  int rows() const { return (height + tile - 1) / tile; }
  int count() const { return columns() * rows(); }
  Rect rect(int index) const;
};

// One trace over every tile of a grid: `render` traces once, `validate` once per kind of scene
// it traces (instanced, flattened). Every process of a run sees the same passes in the same order.
struct TilePass {
  TileGrid grid;
  std::vector<Image*> images;          // what the pass writes, in the same order on every process
  std::function<void()> tileFinished;  // counts one tile towards the progress; thread-safe
  HitRecords* records = nullptr;       // the pass's hit records, when asked for: sent with the tile
  // Every tile to the process that rendered it in the pass before: that process keeps what the
  // tile is compared with (validate's reference paths of every sample, path_forks.h).
  bool keepRanks = false;
};

class TileSchedule {
 public:
  virtual ~TileSchedule() = default;
  virtual void beginPass(const TilePass& pass) = 0;
  // The next tile for this process to render, or -1 when it has none left in this pass. Called
  // from the renderer's worker threads; it may block until one is known.
  virtual int nextTile() = 0;
  // Tile `index` is complete in every image of the pass. Called from the worker threads.
  virtual void tileDone(int index) = 0;
  // Every worker thread has stopped (also when the pass was cancelled or failed): returns when
  // the pass is over for this process. The images must not be touched after it returns.
  virtual void endPass() = 0;
};

}  // namespace covariant
