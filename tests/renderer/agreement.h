#pragma once

// The verdict most validate tests assert: the run passes, and every variant expected equal to
// the reference is within the tolerance on every pixel it compares.

#include <covariant/renderer/validation.h>

#include <gtest/gtest.h>

namespace covariant::test {

inline void expectAgreement(const ValidationReport& report) {
  EXPECT_TRUE(report.pass);
  for (const VariantComparison& c : report.variants) {
    if (!c.expectedEqual) continue;
    EXPECT_EQ(c.pixelsOverTolerance, 0u) << c.name;
    EXPECT_LT(c.maxAbsError, report.tolerance) << c.name;
  }
}

}  // namespace covariant::test
