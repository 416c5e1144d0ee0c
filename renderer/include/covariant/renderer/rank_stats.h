#pragma once

#include <cstdint>

namespace covariant {

// One rank of a distributed run (docs/distributed.md).
struct RankStats {
  int tiles = 0;             // rendered by this rank
  int threads = 0;           // its worker threads
  double busySeconds = 0.0;  // thread time spent rendering tiles, summed over its threads
  std::uint64_t bytesSent = 0;
};

}  // namespace covariant
