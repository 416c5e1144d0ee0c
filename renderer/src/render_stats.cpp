#include <covariant/renderer/render_stats.h>

namespace covariant {

double RenderStats::parallelEfficiency() const {
  double busy = 0.0, threads = 0.0;
  for (const RankStats& rank : ranks) {
    busy += rank.busySeconds;
    threads += rank.threads;
  }
  return threads > 0 && renderSeconds > 0 ? busy / (threads * renderSeconds) : 0.0;
}

}  // namespace covariant
