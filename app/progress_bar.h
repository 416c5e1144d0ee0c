#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace covariant {

// A one-line progress bar on stderr, drawn only when stderr is a terminal and not --quiet.
// update() may be called from any thread; it redraws at most every 100 ms.
class ProgressBar {
 public:
  ProgressBar(std::string label, bool enabled);
  ~ProgressBar();
  void update(double fraction);
  void finish();
  bool enabled() const { return enabled_; }

 private:
  std::string label_;
  bool enabled_;
  bool finished_ = false;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace covariant
