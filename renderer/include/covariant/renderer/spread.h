#pragma once

// A measured figure over its repetitions: the median with its spread. Every timing in the
// project (bench, cull, the validation report's culling aside) is summarised by this one.

#include <vector>

namespace covariant {

struct Spread {
  double median = 0.0;
  double min = 0.0;
  double max = 0.0;  // min and max over the repetitions are the spread
  int repetitions = 0;
};

// The median, min and max of `samples` (all 0 when there are none).
Spread summarize(std::vector<double> samples);

}  // namespace covariant
