#pragma once

// A tile schedule that hands out every tile in order, as a distributed run's rank does with its
// share: the renderer then renders each tile alone (under adaptive sampling, with its halo).

#include <covariant/renderer/tile_schedule.h>

#include <atomic>

namespace covariant::test {

class EveryTile : public TileSchedule {
 public:
  void beginPass(const TilePass& pass) override { count_ = pass.grid.count(); }
  int nextTile() override {
    const int tile = next_++;
    return tile < count_ ? tile : -1;
  }
  void tileDone(int) override {}
  void endPass() override { next_ = 0; }

 private:
  int count_ = 0;
  std::atomic<int> next_{0};
};

}  // namespace covariant::test
