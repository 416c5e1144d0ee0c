#include <covariant/report/run_stats.h>

#include <sys/resource.h>
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace covariant {

std::string formatSeconds(double seconds) {
  char text[32];
  if (seconds >= 100.0)
    std::snprintf(text, sizeof text, "%.0f s", seconds);
  else if (seconds >= 0.01)
    std::snprintf(text, sizeof text, "%.3g s", seconds);
  else
    std::snprintf(text, sizeof text, "%.3g ms", std::max(seconds, 0.0) * 1e3);
  return text;
}

std::int64_t peakRssBytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::int64_t>(usage.ru_maxrss) * 1024;  // Linux reports KiB
}

std::string renderStatsJson(const RenderStats& stats) {
  nlohmann::ordered_json j;
  j["width"] = stats.width;
  j["height"] = stats.height;
  j["spp"] = stats.spp;
  if (stats.inRounds) j["spp_mean"] = stats.meanSamplesPerPixel();  // spp is then the cap
  j["rays_primary"] = stats.raysPrimary;
  j["rays_shadow"] = stats.raysShadow;
  j["rays_bounce"] = stats.raysBounce;
  j["build_seconds"] = stats.buildSeconds;
  j["render_seconds"] = stats.renderSeconds;
  j["mrays_per_second"] = stats.mraysPerSecond();
  j["instances"] = stats.instances;
  j["prototypes"] = stats.prototypes;
  j["triangles_unique"] = stats.trianglesUnique;
  j["triangles_instanced"] = stats.trianglesInstanced;
  j["peak_rss_bytes"] = peakRssBytes();
  if (!stats.ranks.empty()) {
    j["ranks"] = stats.ranks.size();
    nlohmann::ordered_json ranks = nlohmann::ordered_json::array();
    std::uint64_t bytes = 0;
    for (const RankStats& rank : stats.ranks) {
      ranks.push_back({{"tiles", rank.tiles},
                       {"threads", rank.threads},
                       {"busy_seconds", rank.busySeconds},
                       {"bytes_sent", rank.bytesSent}});
      bytes += rank.bytesSent;
    }
    j["per_rank"] = std::move(ranks);
    j["bytes_sent"] = bytes;
    j["parallel_efficiency"] = stats.parallelEfficiency();
  }
  return j.dump(2) + "\n";
}

std::string distributedSummary(const RenderStats& stats) {
  if (stats.ranks.empty()) return {};
  char text[64];
  std::snprintf(text, sizeof text, ", %zu ranks, parallel efficiency %.2f", stats.ranks.size(),
                stats.parallelEfficiency());
  return text;
}

}  // namespace covariant
