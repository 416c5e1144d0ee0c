#pragma once

// Dynamic load balancing across the ranks of a distributed run (docs/distributed.md): rank 0
// renders tiles and hands the others one tile per request, keeping a few requests in flight per
// rank, so that a slow rank takes fewer tiles; each finished tile's pixels (every channel of
// every image of the pass) go back to rank 0, which alone holds the complete images.

#include <covariant/renderer/renderer.h>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <covariant/cluster/cluster.h>
#include <covariant/cluster/failure.h>

namespace covariant {

class TileExchange final : public TileSchedule {
 public:
  explicit TileExchange(Cluster& cluster) : cluster_(cluster) {}

  // Points the renderer's settings at this exchange; nothing changes outside a distributed run.
  // The settings' cancel flag (Ctrl-C) then stops every rank.
  void prepare(RenderSettings& settings);
  // Runs `work`, which renders with the prepared settings, on a helper thread while this thread
  // (the one that started MPI) exchanges the messages. When some rank fails or Ctrl-C comes,
  // every rank stops and throws ClusterStop carrying the first failure.
  void run(const std::function<void()>& work);
  // On rank 0, the whole run's statistics: rays summed, one RankStats per rank. Collective.
  RenderStats combine(RenderStats local);
  // On rank 0, validate's path forks of every rank: each rank counted those of the tiles it
  // rendered, so the counts add up and each tied pixel comes from one rank. Collective.
  void combine(PathForks& forks);

  void beginPass(const TilePass& pass) override;
  int nextTile() override;
  void tileDone(int index) override;
  void endPass() override;

 private:
  void pump(const std::atomic<bool>& workDone);
  void handle(const Transport::Message& message);
  void handleRequest(int source, int pass);
  void handleResult(int source, const std::string& bytes);
  void answerWaitingRequests();
  void requestTiles();
  void fail(Failure failure);
  bool finishedHere();
  std::string packTile(int index) const;
  int takeTile(int rank);

  Cluster& cluster_;
  int depth_ = 2;  // requests a rank keeps in flight: 8 per thread + 1 (distributed.md)
  std::atomic<bool> stop_{false};
  const std::atomic<bool>* cancel_ = nullptr;  // the caller's flag, which prepare() replaces
  std::mutex mutex_;
  std::condition_variable changed_;

  // The current pass (every rank counts passes from 1).
  int pass_ = 0;
  bool active_ = false;
  TilePass current_;
  std::atomic<int> next_{0};                          // rank 0: the next tile to hand out
  int completed_ = 0;                                 // rank 0: tiles of the pass in the images
  std::vector<std::pair<int, int>> waitingRequests_;  // rank 0: (rank, pass) not begun yet
  std::vector<int> owners_;                           // rank 0: who rendered each tile
  std::vector<std::deque<int>> ownTiles_;  // rank 0, TilePass::keepRanks: each rank's tiles left

  // Other ranks: tiles assigned but not started, requests unanswered, finished tiles to send.
  std::deque<int> assigned_;
  int outstanding_ = 0;
  bool exhausted_ = false;
  std::deque<std::string> outbox_;

  // Failures: the first one seen on rank 0; on the others, the verdict rank 0 sent.
  std::optional<Failure> workFailure_;
  std::optional<Failure> firstFailure_;
  std::optional<Failure> verdict_;
  std::vector<bool> reported_;
  int reports_ = 0;
  bool reportSent_ = false, stopSent_ = false;

  // Statistics of this rank.
  std::atomic<int> tiles_{0};
  std::atomic<std::int64_t> busyNanoseconds_{0};
  int threads_ = 1;
};

}  // namespace covariant
