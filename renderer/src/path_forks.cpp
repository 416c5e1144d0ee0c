#include "path_forks.h"

#include <covariant/renderer/setting_error.h>

#include <algorithm>
#include <glm/glm.hpp>

namespace covariant {

namespace {

// A pixel some path of which forked neither at a tie nor where it was sensitive, while tallying
// (finish() turns it into PathForks::kComparedPixel).
constexpr std::uint8_t kForkedOtherwise = 2;

bool sameVertex(const PathBounce& a, const PathBounce& b) {
  if (a.ended || b.ended) return a.ended == b.ended;
  return a.instance == b.instance && a.primitive == b.primitive;
}

// The same vertex lit by other lights: a shadow edge its shadow rays decided by rounding.
bool litOtherwise(const PathBounce& a, const PathBounce& b) {
  return !a.ended && a.lit != b.lit;
}

// Two continuation rays from the same vertex whose directions agree to within `margin` (the tie
// margin: the rounding of world's frame) and found other vertices where that rounding decides, one
// of them at a grazing angle or a triangle's edge: a geometric tie, as two traces' camera rays
// that saw other triangles are (hit_records.h). A naive variant's ray goes elsewhere: no tie.
// The largest component of the difference of the two rays' directions.
float directionDifference(const PathBounce& a, const PathBounce& b) {
  const glm::vec3 d = glm::abs(a.direction - b.direction);
  return std::max(d.x, std::max(d.y, d.z));
}

bool sameRayAtABoundary(const PathBounce& a, const PathBounce& b, double margin) {
  if (!(a.grazing || b.grazing)) return false;
  return double(directionDifference(a, b)) < margin;
}

// The bounces of a path, the camera's hit first, `length` of them (ended ones after its end).
void layOut(const PathBounce& camera, const PathRecord& record, PathBounce* out, int length) {
  out[0] = camera;
  for (int k = 1; k < length; ++k) {
    const std::size_t b = std::size_t(k - 1);
    if (b < record.bounces.size()) {
      out[k] = record.bounces[b];
    } else {
      out[k] = PathBounce{};
      out[k].ended = true;
    }
  }
}

}  // namespace

int firstFork(const PathBounce* a, const PathBounce* b, int length, double tieMargin, bool& tie) {
  tie = false;
  for (int k = 0; k < length; ++k) {
    // The reference's decisions alone: a variant's own near a boundary it drew wrongly is no tie.
    tie = tie || a[k].margin < tieMargin || a[k].grazing;
    if (!sameVertex(a[k], b[k])) {
      // Another camera hit: a geometric tie of two traces (hit_records.h); a continuation ray
      // a rounding away from the reference's at a boundary, likewise.
      tie = tie || k == 0 || sameRayAtABoundary(a[k], b[k], tieMargin);
      return k;
    }
    if (litOtherwise(a[k], b[k])) {
      tie = true;
      return k;
    }
    if (a[k].ended) return -1;
  }
  return -1;
}

std::uint64_t pathForkBytes(int width, int height, int spp, int maxBounces) {
  return std::uint64_t(width) * std::uint64_t(height) * std::uint64_t(spp) *
         (std::uint64_t(maxBounces + 1) * (sizeof(PathBounce) + sizeof(float)) + 1);
}

PathForkTally::PathForkTally(PathForks& forks,
                             const std::vector<const ShadingVariantInfo*>& variants, int width,
                             int height, int spp, int maxBounces)
    : forks_(forks),
      reference_(std::size_t(std::find(variants.begin(), variants.end(), forks.reference) -
                             variants.begin())),
      width_(width),
      spp_(spp),
      length_(maxBounces + 1),
      variants_(variants.size()) {
  if (reference_ == variants.size() || forks.reference->tracesFlattenedScene)
    throw SettingError("paths.reference",
                       "the paths' reference must be a rendered variant of the instanced scene");
  // A sample whose camera ray missed in the reference's trace: ended at the camera.
  PathBounce missed;
  missed.ended = true;
  kept_.assign(std::size_t(width) * height * spp * length_, missed);
  for (const ShadingVariantInfo* info : forks.perturbed)
    perturbed_.push_back(
        std::size_t(std::find(variants.begin(), variants.end(), info) - variants.begin()));
  left_.assign(std::size_t(width) * height * spp, std::uint8_t(length_));
  spread_.assign(kept_.size(), 0.f);
  const std::size_t counters = variants_ * length_ * 2;
  counts_ = std::make_unique<std::atomic<std::uint64_t>[]>(counters);
  for (std::size_t c = 0; c < counters; ++c) counts_[c] = 0;
  forks_.bounces.assign(variants_, std::vector<BounceForks>(length_));
  forks_.tiedPixels.assign(variants_, std::vector<std::uint8_t>(std::size_t(width) * height, 0));
}

void PathForkTally::add(std::size_t variant, int i, int j, int s, const PathBounce& camera,
                        const PathRecord& record) {
  PathBounce* kept = kept_.data() + slot(i, j, s);
  if (variant == reference_) return layOut(camera, record, kept, length_);
  thread_local std::vector<PathBounce> path;  // no allocation per sample
  path.resize(std::size_t(length_));
  layOut(camera, record, path.data(), length_);
  bool tie = false;
  const int fork = firstFork(kept, path.data(), length_, forks_.tieMargin, tie);
  std::uint8_t& left = left_[slot(i, j, s) / std::size_t(length_)];
  float* spread = spread_.data() + slot(i, j, s);
  if (isPerturbed(variant)) {
    if (fork >= 0) left = std::min(left, std::uint8_t(fork));
    for (int k = 1; k < length_ && !path[std::size_t(k)].ended && !kept[k].ended; ++k)
      spread[k] = std::max(spread[k], directionDifference(kept[k], path[std::size_t(k)]));
    return;
  }
  // kTiedPaths: forked at ties only so far; kSensitivePaths: at ties or where a perturbed
  // reference had left already; kForkedOtherwise: the pixel is compared as it is.
  std::uint8_t& pixel = forks_.tiedPixels[variant][std::size_t(j) * width_ + i];
  if (fork < 0) return;
  const std::size_t c = (variant * length_ + std::size_t(fork)) * 2;
  counts_[c].fetch_add(1, std::memory_order_relaxed);
  if (tie) counts_[c + 1].fetch_add(1, std::memory_order_relaxed);
  // Sensitive: a perturbed path had left the reference's by then, and the variant's ray is no
  // further from the reference's than a perturbed one's is at that bounce.
  const bool sensitive = !tie && fork > 0 && left <= fork && !path[std::size_t(fork)].ended &&
                         directionDifference(kept[fork], path[std::size_t(fork)]) <= spread[fork];
  if (pixel == kForkedOtherwise || !(tie || sensitive))
    pixel = kForkedOtherwise;
  else
    pixel = sensitive || pixel == PathForks::kSensitivePaths ? PathForks::kSensitivePaths
                                                             : PathForks::kTiedPaths;
}

void PathForkTally::finish() {
  for (std::size_t v = 0; v < variants_; ++v) {
    for (int k = 0; k < length_; ++k) {
      const std::size_t c = (v * length_ + std::size_t(k)) * 2;
      forks_.bounces[v][k] = {counts_[c].load(), counts_[c + 1].load()};
    }
    for (std::uint8_t& pixel : forks_.tiedPixels[v])
      if (pixel == kForkedOtherwise) pixel = PathForks::kComparedPixel;
  }
}

}  // namespace covariant
