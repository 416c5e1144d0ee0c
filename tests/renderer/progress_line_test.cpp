// The progress line: elapsed time and an ETA, and never wider than the terminal, so that a
// narrow terminal does not wrap it into lines that the next redraw cannot clear.

#include "progress_bar.h"

#include <gtest/gtest.h>

namespace covariant {
namespace {

TEST(ProgressLine, ShowsElapsedAndTheRemainingTimeAtTheRateSoFar) {
  const std::string line = progressLine("rendering", 0.25, 10.0, 120);
  EXPECT_NE(line.find(" 25%"), std::string::npos) << line;
  EXPECT_NE(line.find("0:10 elapsed, ETA 0:30"), std::string::npos) << line;
  EXPECT_NE(line.find("[##########"), std::string::npos) << "40 wide, a quarter filled: " << line;
  EXPECT_NE(progressLine("rendering", 0.5, 3725.0, 120).find("1:02:05 elapsed, ETA 1:02:05"),
            std::string::npos);
  EXPECT_NE(progressLine("rendering", 0.0, 0.0, 120).find("ETA --:--"), std::string::npos)
      << "no rate before any work is done";
}

TEST(ProgressLine, FitsEveryTerminalWidth) {
  for (int columns = 1; columns <= 200; ++columns) {
    const std::string line = progressLine("validating", 0.5, 12.0, columns);
    EXPECT_LE(static_cast<int>(line.size()), std::max(0, columns - 1)) << columns;
  }
  EXPECT_EQ(progressLine("rendering", 0.5, 12.0, 30).find('['), std::string::npos)
      << "the bar goes first when the line does not fit";
  EXPECT_EQ(progressLine("rendering", 0.5, 12.0, 40).rfind("rendering", 0), 0u);
}

}  // namespace
}  // namespace covariant
